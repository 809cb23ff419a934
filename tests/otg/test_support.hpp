// Shared helpers of the otg tests: random cases (core::Random, fixed seeds, the MLA_TEST_SCALE
// knob of tests/test_scale.hpp) and an independent check of a trajectory against its problem.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "mla/core/random.hpp"
#include "mla/otg/trajectory.hpp"
#include "mla/otg/types.hpp"
#include "../test_scale.hpp"

namespace mla::otg::testing {

// Number of random cases: `base` times MLA_TEST_SCALE (default 1).
inline int scaled(int base) { return static_cast<int>(base * mla::test::scale()); }

struct Case {
  State start;
  double target = 0.0;
  Limits limits;
};

// The case as a line of `mla otg batch` input (reproduces a failure from the command line).
inline std::string csv_row(const Case& c) {
  char line[400];
  std::snprintf(line, sizeof line, "x,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", c.start.p,
                c.start.v, c.start.a, c.target, c.limits.v_max, c.limits.a_max, c.limits.d_max,
                c.limits.j_max);
  return line;
}

// Log-uniform random number in [lo, hi].
inline double log_uniform(core::Random& rng, double lo, double hi) {
  return std::exp(rng.uniform(std::log(lo), std::log(hi)));
}

// A random start inside the limits (|a| <= min(a_max, d_max), velocity never needs to exceed
// v_max) and a target at a distance spread over several orders of magnitude of the move's
// natural scale.
inline Case random_case(core::Random& rng, bool symmetric) {
  Case c;
  c.limits.v_max = log_uniform(rng, 0.05, 20.0);
  c.limits.a_max = log_uniform(rng, 0.05, 50.0);
  c.limits.d_max = symmetric ? c.limits.a_max : c.limits.a_max * log_uniform(rng, 0.25, 4.0);
  c.limits.j_max = log_uniform(rng, 0.05, 500.0);
  const double a_bound = std::min(c.limits.a_max, c.limits.d_max);
  for (;;) {
    c.start.v = c.limits.v_max * rng.uniform(-1.0, 1.0) * (rng.index(4) == 0 ? 0.0 : 1.0);
    c.start.a = a_bound * rng.uniform(-1.0, 1.0) * (rng.index(4) == 0 ? 0.0 : 1.0);
    const double vn = c.start.v + c.start.a * std::fabs(c.start.a) / (2.0 * c.limits.j_max);
    if (std::fabs(vn) <= c.limits.v_max) break;
  }
  c.start.p = rng.uniform(-10.0, 10.0);
  // Natural length scale: distance covered at v_max during the time to reach a_max and v_max.
  const double scale = c.limits.v_max * (c.limits.v_max / c.limits.a_max +
                                         c.limits.a_max / c.limits.j_max);
  c.target = c.start.p + scale * log_uniform(rng, 1e-4, 30.0) * (rng.index(2) ? 1.0 : -1.0);
  return c;
}

// A problem of several axes in generate_synchronized's arrays, each axis a case of `draw()`
// (called once per axis, in order: a draw may take more from the same generator).
struct AxesProblem {
  std::vector<Case> cases;
  std::vector<State> starts;
  std::vector<double> targets;
  std::vector<Limits> limits;
};
template <typename Draw>
AxesProblem random_axes(std::size_t axes, Draw&& draw) {
  AxesProblem p;
  for (std::size_t k = 0; k < axes; ++k) {
    const Case c = draw();
    p.cases.push_back(c);
    p.starts.push_back(c.start);
    p.targets.push_back(c.target);
    p.limits.push_back(c.limits);
  }
  return p;
}

// True when the start is inside the limits: |a| <= a_max, |v| <= v_max and the natural
// velocity |v + a|a|/(2 j_max)| <= v_max (relative tolerance `tol`).
inline bool starts_inside(const State& s, const Limits& l, double tol = 1e-12) {
  const double vn = s.v + s.a * std::fabs(s.a) / (2.0 * l.j_max);
  return std::fabs(s.a) <= l.a_max * (1.0 + tol) && std::fabs(s.v) <= l.v_max * (1.0 + tol) &&
         std::fabs(vn) <= l.v_max * (1.0 + tol);
}

// Independent check of a trajectory against its problem. It uses only the start state and the
// segments' durations and jerks: the jerk is integrated here (long double), and the stored
// segment states, the sampling (at()) and the held end state are compared with it. Checked:
// - the segments are contiguous, positive and finite, |j| <= j_max;
// - the integrated end is (target, 0, 0) and the trajectory holds it after its end;
// - the reported recovery stage (info().recovery_s) is empty for a start inside the limits;
//   for a start outside, it ends inside the limits (|a| <= a_max, |v| and the natural velocity
//   within v_max), and not a segment later than it has to; during it |a| and |v| never exceed
//   their initial or natural values;
// - after it, |v| <= v_max, and |a| <= a_max before the final braking, |a| <= d_max during it
//   (types.hpp: the final braking begins at the last instant before the end at which the
//   acceleration is zero; with no such instant, an initial |a| above d_max may only fall).
// `expected_duration` >= 0 is compared with the duration. Returns "" or the first problem.
inline std::string check_trajectory(const Trajectory& traj, const State& start, double target,
                                    const Limits& l, double expected_duration = -1.0) {
  using Real = long double;
  const double tol = 1e-9;
  const double J = l.j_max, A = l.a_max, D = l.d_max, V = l.v_max;
  const double vn0 = start.v + start.a * std::fabs(start.a) / (2.0 * J);
  const double a_scale = std::max({A, D, std::fabs(start.a)});
  const double T = traj.duration();
  // Scales of the rounding: the magnitudes involved, and the rounding of the acceleration
  // (an ulp of a_scale) integrated over the whole duration (for days-long time-fixed moves).
  const double v_scale = std::max({V, std::fabs(start.v), std::fabs(vn0), 1e-6 * a_scale * T});
  const double p_scale = std::max({std::fabs(start.p), std::fabs(target),
                                   std::fabs(target - start.p), v_scale * T}) +
                         1e-300;
  char buffer[320];
  const auto fail = [&](const char* what, double got, double bound) {
    std::snprintf(buffer, sizeof buffer, "%s: %.17g (bound %.17g), duration %.17g, type %s", what,
                  got, bound, T, to_string(traj.info().type));
    return std::string(buffer);
  };
  if (!std::isfinite(T) || T < 0.0) return fail("duration", T, 0.0);
  if (expected_duration >= 0.0 &&
      std::fabs(T - expected_duration) > 1e-9 * std::max(1.0, expected_duration)) {
    return fail("duration differs from the expected one", T, expected_duration);
  }
  // Integrate the jerk.
  struct Piece {
    double t0, d, j;
    Real p, v, a;  // state at t0, integrated here
  };
  std::vector<Piece> pieces;
  Real p = start.p, v = start.v, a = start.a, t = 0.0L;
  for (std::size_t i = 0; i < traj.segment_count(); ++i) {
    const Segment& seg = traj.segment(i);
    if (!(seg.duration > 0.0) || !std::isfinite(seg.duration)) {
      return fail("segment duration", seg.duration, 0.0);
    }
    if (std::fabs(seg.t0 - static_cast<double>(t)) > 1e-12 * std::max(1.0, T)) {
      return fail("segment start time", seg.t0, static_cast<double>(t));
    }
    if (!(std::fabs(seg.j) <= J * (1.0 + 1e-12))) return fail("|jerk|", std::fabs(seg.j), J);
    if (std::fabs(seg.p - static_cast<double>(p)) > tol * p_scale) {
      return fail("stored segment position differs from the integrated jerk", seg.p,
                  static_cast<double>(p));
    }
    if (std::fabs(seg.v - static_cast<double>(v)) > tol * v_scale) {
      return fail("stored segment velocity differs from the integrated jerk", seg.v,
                  static_cast<double>(v));
    }
    if (std::fabs(seg.a - static_cast<double>(a)) > tol * a_scale) {
      return fail("stored segment acceleration differs from the integrated jerk", seg.a,
                  static_cast<double>(a));
    }
    pieces.push_back({seg.t0, seg.duration, seg.j, p, v, a});
    const Real d = seg.duration, j = seg.j;
    p += d * (v + d * (a / 2 + d * j / 6));
    v += d * (a + d * j / 2);
    a += d * j;
    t += d;
  }
  if (std::fabs(static_cast<double>(t) - T) > 1e-12 * std::max(1.0, T)) {
    return fail("duration differs from the sum of the segments", T, static_cast<double>(t));
  }
  if (std::fabs(static_cast<double>(p) - target) > tol * p_scale) {
    return fail("end position", static_cast<double>(p), target);
  }
  if (std::fabs(static_cast<double>(v)) > tol * v_scale) {
    return fail("end velocity", static_cast<double>(v), 0.0);
  }
  if (std::fabs(static_cast<double>(a)) > tol * a_scale) {
    return fail("end acceleration", static_cast<double>(a), 0.0);
  }
  const Sample after = traj.at(T + 1.0 + T);
  if (after.p != target || after.v != 0.0 || after.a != 0.0 || after.j != 0.0) {
    return fail("state held after the end", after.p, target);
  }
  // Sampling: at() against the integration, at a few instants of every segment.
  for (const Piece& pc : pieces) {
    for (const double f : {0.0, 0.37, 1.0}) {
      const Real dt = pc.d * f;
      const Sample s = traj.at(pc.t0 + static_cast<double>(dt));
      const Real ps = pc.p + dt * (pc.v + dt * (pc.a / 2 + dt * pc.j / 6));
      const Real vs = pc.v + dt * (pc.a + dt * pc.j / 2);
      // (at the instant between two segments, at() may give either: compare within tolerance)
      if (std::fabs(s.p - static_cast<double>(ps)) > tol * p_scale ||
          std::fabs(s.v - static_cast<double>(vs)) > tol * v_scale) {
        return fail("sampled position differs from the integrated jerk", s.p,
                    static_cast<double>(ps));
      }
    }
  }
  // The recovery stage (info().recovery_s) ends inside the limits, not a segment later than
  // needed, and the trajectory stays inside from then on.
  const auto v_extreme = [](const Piece& pc) {  // max |v| over the segment
    Real m = std::max(std::fabs(pc.v), std::fabs(pc.v + pc.d * (pc.a + pc.d * pc.j / 2)));
    if (pc.j != 0.0) {
      const Real tz = -pc.a / pc.j;  // where a = 0
      if (tz > 0 && tz < pc.d) m = std::max(m, std::fabs(pc.v + tz * (pc.a + tz * pc.j / 2)));
    }
    return static_cast<double>(m);
  };
  const auto a_end = [](const Piece& pc) { return static_cast<double>(pc.a + pc.d * pc.j); };
  const auto inside_at = [&](const Piece& pc) {
    return starts_inside({static_cast<double>(pc.p), static_cast<double>(pc.v),
                          static_cast<double>(pc.a)},
                         l, tol);
  };
  const double recovery = traj.info().recovery_s;
  if (!(recovery >= 0.0 && recovery <= T)) return fail("recovery stage", recovery, T);
  if (starts_inside(start, l) && recovery != 0.0) {
    return fail("recovery stage for a start inside the limits", recovery, 0.0);
  }
  std::size_t first_inside = 0;
  while (first_inside < pieces.size() &&
         pieces[first_inside].t0 < recovery - 1e-12 * std::max(1.0, T)) {
    ++first_inside;
  }
  if (first_inside < pieces.size() && !inside_at(pieces[first_inside])) {
    return fail("the state after the recovery stage is not inside the limits", recovery, 0.0);
  }
  if (first_inside == pieces.size() && !(std::fabs(static_cast<double>(v)) <= V)) {
    return fail("the recovery stage ends outside the limits", recovery, 0.0);
  }
  for (std::size_t k = 0; k < first_inside; ++k) {  // the recovery: no wild excursions
    if (k > 0 && inside_at(pieces[k])) {
      return fail("the recovery stage goes on inside the limits", pieces[k].t0, recovery);
    }
    if (v_extreme(pieces[k]) > v_scale * (1.0 + tol)) {
      return fail("|v| during the recovery", v_extreme(pieces[k]), v_scale);
    }
    if (std::fabs(a_end(pieces[k])) > std::max(A, std::fabs(start.a)) * (1.0 + tol)) {
      return fail("|a| during the recovery", std::fabs(a_end(pieces[k])), A);
    }
  }
  for (std::size_t k = first_inside; k < pieces.size(); ++k) {
    if (v_extreme(pieces[k]) > V + tol * v_scale) {
      return fail("|v| after the recovery", v_extreme(pieces[k]), V);
    }
  }
  // The final braking: from the last instant before the end of the motion with a = 0 (a
  // trailing hold at rest on the target, info().hold_s, is not part of the motion).
  const double a_zero = 1e-12 * a_scale;
  std::size_t motion_end = pieces.size();
  if (traj.info().hold_s > 0.0) {
    const Piece& last = pieces.back();
    if (last.j != 0.0 || std::fabs(static_cast<double>(last.a)) > a_zero ||
        std::fabs(static_cast<double>(last.v)) > tol * v_scale ||
        std::fabs(last.d - traj.info().hold_s) > 1e-9 * std::max(1.0, T)) {
      return fail("the hold at the end is not at rest", last.d, traj.info().hold_s);
    }
    --motion_end;
  }
  double t_brake = -1.0;
  for (std::size_t k = first_inside; k < motion_end; ++k) {
    const Piece& pc = pieces[k];
    const double a0 = static_cast<double>(pc.a), a1 = a_end(pc);
    if (std::fabs(a0) <= a_zero) t_brake = pc.t0;
    if ((a0 > a_zero && a1 < -a_zero) || (a0 < -a_zero && a1 > a_zero)) {
      t_brake = pc.t0 - a0 / pc.j;
    }
    if (std::fabs(a1) <= a_zero && k + 1 < motion_end) t_brake = pc.t0 + pc.d;
  }
  bool falling = t_brake < 0.0;  // no zero: an initial |a| above d_max may only fall
  for (std::size_t k = first_inside; k < pieces.size(); ++k) {
    const Piece& pc = pieces[k];
    const double a0 = std::fabs(static_cast<double>(pc.a)), a1 = std::fabs(a_end(pc));
    // (A profile whose cruise velocity is zero, the full stop of eq. 4.14 or its time-fixed
    // form that stops and holds, has no final braking stage: its first stage brakes to rest,
    // bounded by a_max, eq. 4.3.)
    const ProfileInfo& info = traj.info();
    const bool brakes_in_first_stage =
        info.type == ProfileType::FullStop ||
        (info.type == ProfileType::TimeFixed && info.cruise_velocity == 0.0);
    const double brake_bound = brakes_in_first_stage ? A : D;
    double bound0 = brake_bound, bound1 = brake_bound;
    if (pc.t0 + pc.d <= t_brake) {  // before the final braking
      bound0 = bound1 = A;
    } else if (pc.t0 < t_brake) {  // the acceleration crosses zero inside: the braking begins
      bound0 = A;
    } else {
      falling = falling && a1 < a0;
      if (falling) bound0 = bound1 = std::max(A, brake_bound);
    }
    if (a0 > bound0 + tol * a_scale || a1 > bound1 + tol * a_scale) {
      return fail(bound0 == A && bound1 == A ? "|a| before the final braking"
                                             : "|a| during the final braking",
                  std::max(a0, a1), bound1);
    }
  }
  return "";
}

// gtest form of check_trajectory.
inline void expect_valid(const Trajectory& traj, const State& start, double target,
                         const Limits& limits, double expected_duration = -1.0) {
  const std::string problem = check_trajectory(traj, start, target, limits, expected_duration);
  EXPECT_EQ(problem, "") << csv_row({start, target, limits});
}

}  // namespace mla::otg::testing
