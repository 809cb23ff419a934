// The thesis' experiments on the joints (Sec. 3.2), run on the plant and analysed with
// mla::ident's tools:
//  - the stepped sweep of the valve command and its steady-state gain curve (Sec. 3.2.1,
//    Fig. 3.10) -> the dead zone, the offset and the compensation K^-1 (eq. 3.3) that the
//    joint controllers use;
//  - the step response to a +15 % valve step (Fig. 3.9) -> the delay (Table 3.2), by
//    ident::step_metrics on the joint velocity (the first time it reaches 2 % of its change);
//  - the open-loop Bode test (Sec. 3.2.2, eqs. 3.4-3.5): the velocity reference
//    w_in(t) = A_in sin(2 pi f t), A_in = 5 deg/s, sent to the valve through K^-1, the velocity
//    response measured by the encoder (central differences), its gain A_out / A_in at each f
//    from ident::estimate_frf (H1 at the excitation's bin) -> the -3 dB bandwidth (Table 3.3).
// The joint under test moves alone, the others' valves closed, with no load.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mla/ident/gain_curve.hpp"
#include "mla/joint/plant.hpp"

namespace mla::joint {

// The joint's gain curve from the thesis' sweep (ident::SweepDesign defaults: +-15 %, 0.1 %
// steps up to 3 %, 1 % beyond, 4 s per level), the noise-free joint velocity recorded at
// 100 Hz. Throws std::invalid_argument (plant parameters, or an analysis that fails).
[[nodiscard]] ident::GainCurve identify_gain_curve(const kin::ArmHydraulics& hydraulics,
                                                   int joint, const std::string& source);

struct StepTestResult {
  std::vector<double> t_s, u, velocity_rad_s;  // the record, 1 kHz
  double delay_s = 0.0;
  double rise_time_s = 0.0;
  double overshoot_pct = 0.0;
  double steady_velocity_rad_s = 0.0;
};
// A valve step 0 -> `step_u` at t = 1 s, recorded for `duration_s` (> 1 s).
[[nodiscard]] StepTestResult step_test(const kin::ArmHydraulics& hydraulics, int joint,
                                       const std::string& source, double step_u = 0.15,
                                       double duration_s = 12.0);

struct BodeOptions {
  double amplitude_rad_s = 5.0 * 3.14159265358979323846 / 180.0;  // A_in (eq. 3.4)
  double f_min_hz = 0.05, f_max_hz = 8.0;
  int frequencies = 30;           // log-spaced, snapped to a whole number of samples a period
  double fs_hz = 100.0;           // the recording
  int settle_periods = 3;         // discarded
  int measure_periods = 4;        // analysed: segments of 2 periods, 50 % overlap
  std::uint64_t seed = 1;         // encoder noise
  void validate() const;          // std::invalid_argument naming the field and the value
};

struct BodePoint {
  double frequency_hz = 0.0;
  double gain_db = 0.0;     // 20 log10(A_out / A_in), eq. 3.5
  double phase_deg = 0.0;
  double coherence = 0.0;
};

struct BodeResult {
  std::vector<BodePoint> points;
  double low_frequency_gain_db = 0.0;  // at the lowest frequency
  // The first frequency where the gain is 3 dB below the low-frequency gain (interpolated in
  // log f); 0 when the gain never drops that far in the band.
  double bandwidth_hz = 0.0;
};
[[nodiscard]] BodeResult bode_test(const kin::ArmHydraulics& hydraulics, int joint,
                                   const std::string& source, const BodeOptions& options);

// The index of "phi", "alpha" or "beta"; std::invalid_argument listing them otherwise.
[[nodiscard]] int joint_index(const std::string& name);

}  // namespace mla::joint
