// Step-response metrics of a recorded input/output pair (thesis Sec. 3.2.1: the joints' step
// responses and delays, Table 3.2), with the definitions of MATLAB's stepinfo for rise and
// settling times. Times are relative to the step instant, in seconds; values in the output's
// units. Definitions (docs/ident.md):
//   step instant t_s   first sample at which the input has covered half of its change
//   u0, y0             means of the input and output over the samples before t_s
//   u_f, y_f           means over the final window (the last `final_fraction` of t_end - t_s)
//   rise_time_s        from the first crossing of y0 + 0.1 (y_f - y0) to the first crossing of
//                      y0 + 0.9 (y_f - y0), linearly interpolated between samples
//   settling_time_s    the last time |y - y_f| exceeds band |y_f - y0|, interpolated
//   peak, peak_time_s  the largest excursion from y0 in the step's direction (a parabola
//                      through the largest sample and its neighbours)
//   overshoot_pct      100 (|peak - y0| - |y_f - y0|) / |y_f - y0|, 0 when negative
//   delay_s            the first time |y - y0| exceeds delay_threshold |y_f - y0| in the
//                      step's direction, interpolated
//   steady_state_gain  (y_f - y0) / (u_f - u0)
#pragma once

#include <span>

namespace mla::ident {

struct StepOptions {
  double settling_band = 0.02;    // fraction of |y_f - y0|, (0, 0.5]
  double delay_threshold = 0.02;  // fraction of |y_f - y0|, (0, 0.5]
  double final_fraction = 0.05;   // the final window, fraction of t_end - t_s, (0, 0.5]
  void validate() const;          // throws std::invalid_argument naming the field and the value
};

struct StepMetrics {
  double step_time_s = 0.0;  // t_s, in the recording's time
  double input_initial = 0.0, input_final = 0.0;
  double output_initial = 0.0, output_final = 0.0;
  double rise_time_s = 0.0;
  double settling_time_s = 0.0;
  double overshoot_pct = 0.0;
  double peak = 0.0;
  double peak_time_s = 0.0;
  double steady_state_gain = 0.0;
  double delay_s = 0.0;
};

// t strictly increasing (s), u the input, y the output, same lengths. Throws
// std::invalid_argument when the input is not one step (no change, a sample away from both
// levels by more than 1 % of the step, no sample before the step), when the output does not
// move, or when it has not settled within the band at the end of the record.
[[nodiscard]] StepMetrics step_metrics(std::span<const double> t, std::span<const double> u,
                                       std::span<const double> y, const StepOptions& options);

}  // namespace mla::ident
