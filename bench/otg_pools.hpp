// Problem pools of the trajectory generator's benchmarks (otg_categories_bench, the optional
// Ruckig comparison): axis classes (generic SI axes, the scaled and the full-scale arm in
// degrees per Table 5.5 of the thesis, a fast robot) and kinds of start (at rest, moving, moving
// with an acceleration), drawn with core::Random (fixed seeds by the callers).
#pragma once

#include <array>
#include <cmath>

#include "mla/core/random.hpp"
#include "mla/otg/types.hpp"

namespace mla::otg::bench {

enum class AxisClass { GenericSI, ScaledArmDeg, FullScaleArmDeg, FastRobot, Any };
enum class Start { Rest, Moving, MovingAccelerating };

struct Problem {
  State start;
  double target = 0.0;
  Limits limits;
};

inline double log_uniform(mla::core::Random& rng, double lo, double hi) {
  return std::exp(rng.uniform(std::log(lo), std::log(hi)));
}

// Limits and travel of one axis of a class.
inline void draw_axis(mla::core::Random& rng, AxisClass c, Limits& l, double& q_lo, double& q_hi) {
  // Table 5.5 of the thesis, joints 1-3: v [deg/s], a [deg/s^2], j [deg/s^3]; travel [deg] as in
  // the arm files (config/arms).
  static constexpr std::array<std::array<double, 5>, 3> kOlaf{
      {{10.0, 5.0, 2.0, -60.0, 60.0}, {5.0, 4.0, 2.0, -10.0, 95.0}, {10.0, 5.0, 5.0, -20.0, 95.0}}};
  static constexpr std::array<std::array<double, 5>, 3> kDcma{
      {{5.0, 0.3, 0.2, -60.0, 60.0}, {6.0, 0.4, 0.3, -10.0, 95.0}, {8.0, 0.3, 0.2, -20.0, 95.0}}};
  if (c == AxisClass::Any) c = static_cast<AxisClass>(rng.index(4));
  switch (c) {
    case AxisClass::GenericSI:
      l = {log_uniform(rng, 0.05, 20.0), log_uniform(rng, 0.05, 50.0), 0.0,
           log_uniform(rng, 0.05, 500.0)};
      q_lo = -10.0;
      q_hi = 10.0;
      break;
    case AxisClass::ScaledArmDeg:
    case AxisClass::FullScaleArmDeg: {
      const auto& j = (c == AxisClass::ScaledArmDeg ? kOlaf : kDcma)[rng.index(3)];
      l = {j[0], j[1], 0.0, j[2]};
      q_lo = j[3];
      q_hi = j[4];
      break;
    }
    default:
      l = {rng.uniform(2.0, 10.0), rng.uniform(10.0, 50.0), 0.0, log_uniform(rng, 100.0, 5000.0)};
      q_lo = -3.0;
      q_hi = 3.0;
      break;
  }
  l.d_max = l.a_max;
}

inline Problem draw(mla::core::Random& rng, AxisClass c, Start s) {
  Problem p;
  double q_lo = 0.0, q_hi = 0.0;
  draw_axis(rng, c, p.limits, q_lo, q_hi);
  const Limits& l = p.limits;
  for (;;) {
    p.start = {rng.uniform(q_lo, q_hi), 0.0, 0.0};
    if (s != Start::Rest) p.start.v = l.v_max * rng.uniform(-1.0, 1.0);
    if (s == Start::MovingAccelerating) p.start.a = l.a_max * rng.uniform(-1.0, 1.0);
    const double vn = p.start.v + p.start.a * std::fabs(p.start.a) / (2.0 * l.j_max);
    if (std::fabs(vn) <= l.v_max) break;
  }
  p.target = rng.uniform(q_lo, q_hi);
  return p;
}

}  // namespace mla::otg::bench
