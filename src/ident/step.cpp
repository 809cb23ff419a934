#include "mla/ident/step.hpp"
#include "checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace mla::ident {
namespace {

using detail::num;

void check_fraction(const char* name, double v) {
  if (!(v > 0.0 && v <= 0.5))
    throw std::invalid_argument(std::string(name) + " " + num(v) + " out of range (0, 0.5]");
}

// Time at which the linear interpolation of g between samples i and i + 1 crosses `level`.
double crossing(std::span<const double> t, std::span<const double> g, std::size_t i,
                double level) {
  const double d = g[i + 1] - g[i];
  const double a = d != 0.0 ? (level - g[i]) / d : 0.0;
  return t[i] + std::clamp(a, 0.0, 1.0) * (t[i + 1] - t[i]);
}

}  // namespace

void StepOptions::validate() const {
  check_fraction("settling band", settling_band);
  check_fraction("delay threshold", delay_threshold);
  check_fraction("final fraction", final_fraction);
}

StepMetrics step_metrics(std::span<const double> t, std::span<const double> u,
                         std::span<const double> y, const StepOptions& options) {
  options.validate();
  const std::size_t n = t.size();
  detail::check_series(t, u, y, "t, input and output must have the same length", "sample", "t",
                       "s");
  if (n < 4) throw std::invalid_argument("a step response needs at least 4 samples");
  // The step instant from the input: the first sample past half of the input's change.
  const double u_first = u[0], u_last = u[n - 1];
  const double du_total = u_last - u_first;
  if (du_total == 0.0)
    throw std::invalid_argument("the input does not step (it ends at its initial value " +
                                num(u_first) + ")");
  std::size_t s = 0;
  while (s < n && std::abs(u[s] - u_first) <= 0.5 * std::abs(du_total)) ++s;
  if (s == 0 || s >= n)
    throw std::invalid_argument("the input has no sample before its step");
  for (std::size_t i = 0; i < n; ++i) {
    const double level = i < s ? u_first : u_last;
    if (std::abs(u[i] - level) > 0.01 * std::abs(du_total))
      throw std::invalid_argument("the input is not a single step: " + num(u[i]) + " at t = " +
                                  num(t[i]) + " s, expected " + num(level) + " (within 1 %)");
  }
  StepMetrics m;
  m.step_time_s = t[s];
  const double t_end = t[n - 1];
  if (!(t_end > m.step_time_s))
    throw std::invalid_argument("the record ends at the step instant");
  const double t_final = t_end - options.final_fraction * (t_end - m.step_time_s);
  double u0 = 0.0, y0 = 0.0, uf = 0.0, yf = 0.0;
  std::size_t final_count = 0;
  for (std::size_t i = 0; i < s; ++i) {
    u0 += u[i];
    y0 += y[i];
  }
  u0 /= static_cast<double>(s);
  y0 /= static_cast<double>(s);
  for (std::size_t i = s; i < n; ++i) {
    if (t[i] >= t_final) {
      uf += u[i];
      yf += y[i];
      ++final_count;
    }
  }
  uf /= static_cast<double>(final_count);
  yf /= static_cast<double>(final_count);
  m.input_initial = u0;
  m.input_final = uf;
  m.output_initial = y0;
  m.output_final = yf;
  const double dy = yf - y0;
  if (dy == 0.0 || !(std::abs(dy) > 1e-12 * std::max(std::abs(y0), std::abs(yf))))
    throw std::invalid_argument("the output does not respond to the step (final value " +
                                num(yf) + ", initial " + num(y0) + ")");
  m.steady_state_gain = dy / (uf - u0);
  const double dir = dy > 0.0 ? 1.0 : -1.0;
  const double span = std::abs(dy);
  // The excursion from y0 in the step's direction, in units of |dy| (1 at the final value).
  std::vector<double> g(n);
  for (std::size_t i = 0; i < n; ++i) g[i] = dir * (y[i] - y0) / span;
  // First crossing after the step of `level` (a fraction of the change); the interpolation
  // starts from the last sample before the step.
  auto first_crossing = [&](double level, const char* what) {
    for (std::size_t i = s; i < n; ++i)
      if (g[i] >= level) return crossing(t, g, i - 1, level) - m.step_time_s;
    throw std::invalid_argument(std::string("the output never reaches ") + what);
  };
  const double t10 = first_crossing(0.1, "10 % of its change");
  const double t90 = first_crossing(0.9, "90 % of its change");
  m.rise_time_s = t90 - t10;
  m.delay_s = first_crossing(options.delay_threshold, "the delay threshold");
  // Settling: the last sample outside the band, then the crossing to the next one.
  std::vector<double> e(n);
  for (std::size_t i = 0; i < n; ++i) e[i] = std::abs(g[i] - 1.0);
  std::size_t last = n;
  for (std::size_t i = n; i-- > s;) {
    if (e[i] > options.settling_band) {
      last = i;
      break;
    }
  }
  if (last == n - 1)
    throw std::invalid_argument("the output has not settled within " +
                                num(100.0 * options.settling_band) +
                                " % of its change at the end of the record (t = " + num(t_end) +
                                " s): record longer");
  m.settling_time_s =
      last == n ? 0.0 : crossing(t, e, last, options.settling_band) - m.step_time_s;
  // Peak: largest sample after the step, refined by the parabola through its neighbours.
  std::size_t k = s;
  for (std::size_t i = s; i < n; ++i)
    if (g[i] > g[k]) k = i;
  double tp = t[k], gp = g[k];
  if (k > s && k + 1 < n) {
    const double t0 = t[k - 1] - t[k], t2 = t[k + 1] - t[k];
    const double g0 = g[k - 1] - g[k], g2 = g[k + 1] - g[k];
    // g(x) = a x^2 + b x through (t0, g0), (0, 0), (t2, g2), x relative to t[k].
    const double a = (g0 / t0 - g2 / t2) / (t0 - t2);
    const double b = g0 / t0 - a * t0;
    if (a < 0.0) {
      const double x = std::clamp(-b / (2.0 * a), t0, t2);
      tp = t[k] + x;
      gp = g[k] + a * x * x + b * x;
    }
  }
  m.peak = y0 + dir * span * gp;
  m.peak_time_s = tp - m.step_time_s;
  m.overshoot_pct = std::max(0.0, 100.0 * (gp - 1.0));
  return m;
}

}  // namespace mla::ident
