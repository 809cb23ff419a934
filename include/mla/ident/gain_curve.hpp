// The joints' steady-state gain curve K(u) from a stepped sweep of the valve command (thesis
// Sec. 3.2.1, Fig. 3.10: steps over +-15 %, 0.1 % apart near zero and 1 % elsewhere; the
// velocity measured once steady), its dead zone and offset, and the compensation K^-1 of
// eq. 3.3, u = K^-1(w), made of polynomials fitted by least squares on the curve u = f(w).
// Commands u are valve opening fractions in [-1, 1] (0.15 = 15 %); velocities are in the
// recording's units (e.g. rad/s or deg/s), positions in the matching unit.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mla/viz/svg_plot.hpp"

namespace mla::ident {

// ---- the sweep command (to run on an arm) ----
struct SweepDesign {
  double range = 0.15;          // largest |u|, (0, 1]
  double fine_range = 0.03;     // |u| <= fine_range: fine steps, [0, range]
  double fine_step = 0.001;     // (0, range]
  double coarse_step = 0.01;    // levels k coarse_step beyond fine_range, (0, range]
  double hold_s = 4.0;          // each level is held this long, > 0
  double rest_s = 0.0;          // u = 0 between levels (0: none: +a then -a brings the joint
                                // back), >= 0; a rest shorter than the settling is a bad point
  double fs_hz = 100.0;         // sampling of the command file, > 0
  void validate() const;        // throws std::invalid_argument naming the field and the value
};

// The levels in the order they are sent: by increasing magnitude, +|u| then -|u|, so that the
// joint goes back and forth around its start instead of drifting to a limit.
[[nodiscard]] std::vector<double> sweep_levels(const SweepDesign& design);

struct SweepCommand {
  std::vector<double> t_s, u;
};
// The command sampled at fs: [rest, level 1, rest, level 2, ...]. Throws std::invalid_argument
// beyond 1e8 samples.
[[nodiscard]] SweepCommand sweep_command(const SweepDesign& design);

// ---- the analysis of a recorded sweep ----
inline constexpr int kMaxCompensationDegree = 5;

struct GainCurveOptions {
  double settle_fraction = 0.5;  // the velocity is averaged over the last part of each step
  bool position = false;         // the output is a position: velocity = least-squares slope
  int degree = 3;                // of the K^-1 polynomials, [1, kMaxCompensationDegree]
  // |w| at or below this is "still" (the dead zone); empty: 2 % of the largest |w|.
  std::optional<double> still_threshold;
  void validate() const;
};

struct GainPoint {
  double u = 0.0;         // command
  double velocity = 0.0;  // steady velocity, mean over the steps at this command
  int steps = 0;          // steps averaged
};

// u = K^-1(w): one polynomial per direction of motion, u = sum c_k w^k, evaluated with w
// clamped to the fitted range (the sweep's); 0 -> the offset (centre of the dead zone).
// Allocation-free, for the controllers' real-time path.
struct Compensation {
  int degree = 0;
  std::array<double, kMaxCompensationDegree + 1> positive{}, negative{};  // c_0 .. c_degree
  double w_min = 0.0, w_max = 0.0;  // fitted velocity range (w_min < 0 < w_max)
  double offset = 0.0;
  [[nodiscard]] double command(double w) const noexcept;  // in [-1, 1]
};

struct GainCurve {
  std::vector<GainPoint> points;  // sorted by u
  double still_threshold = 0.0;
  // The dead zone [low, high]: the commands where the fitted branches reach w = 0.
  double dead_zone_low = 0.0, dead_zone_high = 0.0;
  double dead_zone_width = 0.0;  // high - low (a small negative value: no dead zone)
  double offset = 0.0;           // (low + high) / 2
  // Mean slopes dw/du of the moving branches (least-squares lines through the points).
  double gain_positive = 0.0, gain_negative = 0.0;
  Compensation inverse;          // K^-1
  double fit_rms_positive = 0.0, fit_rms_negative = 0.0;  // rms of u - K^-1(w) on each branch
  int points_positive = 0, points_negative = 0, points_still = 0;
};

// The curve of a recording t (s, strictly increasing), u (command, constant over each step),
// y (velocity, or position with options.position). Throws std::invalid_argument for a command
// outside [-1, 1], a step with fewer than 2 (velocity) or 3 (position) settled samples, a
// non-monotonic curve (naming the two commands and velocities), a direction without motion,
// or too few points for the polynomial degree.
[[nodiscard]] GainCurve analyze_gain_curve(std::span<const double> t, std::span<const double> u,
                                           std::span<const double> y,
                                           const GainCurveOptions& options);

// w(u) and the fitted K^-1 against it, with the dead zone.
[[nodiscard]] viz::Figure gain_curve_figure(const GainCurve& curve, const std::string& title);

}  // namespace mla::ident
