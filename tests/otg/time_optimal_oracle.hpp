// The independent oracle of the time-optimal duration (tests only): a slow numerical search over
// the structure of time-optimal third-order profiles ending at rest, written without the
// generator's code. Used by the time-optimality and the synchronization tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "test_support.hpp"

namespace mla::otg::testing {

// ---------------------------------------------------------------------------------------------
// The oracle. Written independently of the generator: it knows only the structure of
// time-optimal third-order profiles ending at rest (Pontryagin: bang-bang jerk with arcs on the
// acceleration and velocity bounds) and searches the whole family numerically:
//  (a) a velocity change at |a| <= a_max from (v0, a0) to (vp, 0) for ANY vp in [-v_max, v_max],
//      an optional cruise at vp, and a braking from vp to rest at |a| <= d_max;
//  (b) for a0 opposing the motion, a jerk ramp of any length t in [0, |a0|/j_max] towards zero
//      acceleration, followed by the fastest braking to rest at |a| <= d_max.
// Every profile of either family that ends on the target is found by scanning its parameter on
// a grid and bisecting each sign change of the position error; the shortest one is the answer.
// ---------------------------------------------------------------------------------------------
struct Kin {
  double p, v, a;
};

// Applies constant jerk j for t seconds.
inline Kin step(Kin k, double j, double t) {
  return {k.p + k.v * t + k.a * t * t / 2.0 + j * t * t * t / 6.0, k.v + k.a * t + j * t * t / 2.0,
          k.a + j * t};
}

// Fastest velocity change to (vt, 0) at |a| <= lim: returns the end state and adds the time.
inline Kin velocity_change(Kin k, double vt, double J, double lim, double& time) {
  // Velocity reached by ramping the acceleration straight to zero.
  const double v_ramp = k.v + k.a * std::fabs(k.a) / (2.0 * J);
  const double dir = vt >= v_ramp ? 1.0 : -1.0;
  // Peak acceleration p (in direction dir): the area of the acceleration profile must be vt - v.
  // Area of ramp a -> p, ramp p -> 0 is (2p^2 - a^2)/(2J) (in the dir frame).
  const double a_dir = dir * k.a;
  const double need = dir * (vt - k.v);
  double peak = std::sqrt(std::max(0.0, J * need + a_dir * a_dir / 2.0));
  double hold = 0.0;
  if (peak > lim) {
    hold = (need - (2.0 * lim * lim - a_dir * a_dir) / (2.0 * J)) / lim;
    peak = lim;
  }
  const double t_up = (peak - a_dir) / J, t_down = peak / J;
  k = step(k, dir * J, t_up);
  k = step(k, 0.0, hold);
  k = step(k, -dir * J, t_down);
  time += t_up + hold + t_down;
  return k;
}

struct Oracle {
  double duration = std::numeric_limits<double>::infinity();
};

inline Oracle oracle(const Case& c, int grid = 600) {
  const double J = c.limits.j_max, A = c.limits.a_max, D = c.limits.d_max, V = c.limits.v_max;
  // Positions relative to the start, so that tiny moves far from the origin keep their precision.
  const Kin k0{0.0, c.start.v, c.start.a};
  const double target = c.target - c.start.p;
  Oracle best;
  // (a) velocity change, cruise, braking.
  auto family_a = [&](double vp, double* cruise_time) {
    double t = 0.0;
    Kin k = velocity_change(k0, vp, J, A, t);
    k = velocity_change(k, 0.0, J, D, t);  // braking from (vp, 0): a velocity change to 0
    if (cruise_time) *cruise_time = t;
    return k.p;  // end position without cruise
  };
  for (double vp : {V, -V}) {  // cruise at the velocity bound
    double t = 0.0;
    const double p = family_a(vp, &t);
    const double cruise = (target - p) / vp;
    if (cruise >= 0.0) best.duration = std::min(best.duration, t + cruise);
  }
  auto scan = [&](auto&& end_position, auto&& duration_of, double lo, double hi) {
    double x_prev = lo, e_prev = end_position(lo) - target;
    if (e_prev == 0.0) best.duration = std::min(best.duration, duration_of(lo));
    for (int i = 1; i <= grid; ++i) {
      // Denser near the ends of the interval (where the profile structure changes).
      const double x = lo + (hi - lo) * 0.5 * (1.0 - std::cos(M_PI * i / grid));
      const double e = end_position(x) - target;
      if (e == 0.0) best.duration = std::min(best.duration, duration_of(x));
      if ((e_prev < 0.0) != (e < 0.0)) {
        double a = x_prev, b = x, ea = e_prev;
        for (int it = 0; it < 200 && b - a > 1e-16 * std::max(1.0, std::fabs(a)); ++it) {
          const double m = 0.5 * (a + b);
          const double em = end_position(m) - target;
          if ((em < 0.0) == (ea < 0.0)) {
            a = m;
            ea = em;
          } else {
            b = m;
          }
        }
        best.duration = std::min(best.duration, duration_of(0.5 * (a + b)));
      }
      x_prev = x;
      e_prev = e;
    }
  };
  // The end position is piecewise smooth in vp with kinks at 0 and at the velocity reached by
  // ramping the acceleration to zero: scan each smooth piece on its own.
  const double v_ramp = c.start.v + c.start.a * std::fabs(c.start.a) / (2.0 * J);
  std::vector<double> knots{-V, V, 0.0, std::clamp(v_ramp, -V, V)};
  std::sort(knots.begin(), knots.end());
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    if (knots[i + 1] <= knots[i]) continue;
    scan([&](double vp) { return family_a(vp, nullptr); },
         [&](double vp) {
           double t = 0.0;
           family_a(vp, &t);
           return t;
         },
         knots[i], knots[i + 1]);
  }
  // (b) the first jerk phase cut short, then the fastest braking.
  if (c.start.a != 0.0) {
    const double dir = c.start.a > 0.0 ? -1.0 : 1.0;  // jerk towards zero acceleration
    const double t_max = std::fabs(c.start.a) / J;
    auto end_b = [&](double t, double* time) {
      Kin k = step(k0, dir * J, t);
      double tt = t;
      k = velocity_change(k, 0.0, J, D, tt);
      if (time) *time = tt;
      return k.p;
    };
    // Only where the braking never needs more than d_max at its start.
    const double t_min = std::max(0.0, (std::fabs(c.start.a) - D) / J);
    scan([&](double t) { return end_b(t, nullptr); },
         [&](double t) {
           double tt = 0.0;
           end_b(t, &tt);
           return tt;
         },
         t_min, t_max);
  }
  return best;
}

}  // namespace mla::otg::testing
