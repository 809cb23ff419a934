// Position ranges [q_min, q_max]: every trajectory (the move, the recovery stage, the full stop)
// stays inside, or the result says it cannot (Result::PositionLimit) and the output is the full
// stop. The positions are checked by an oracle of their own: the segments' jerks integrated in
// long double from the start and sampled densely (and where the velocity vanishes).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "mla/otg/generator.hpp"
#include "test_support.hpp"

namespace mla::otg {
namespace {

using testing::AxesProblem;
using testing::Case;
using testing::check_trajectory;
using testing::csv_row;
using testing::log_uniform;
using testing::random_axes;
using testing::random_case;
using testing::scaled;

// Lowest and highest position of the trajectory, integrated in long double from `start`.
void sampled_extremes(const Trajectory& t, const State& start, long double& lo, long double& hi) {
  using Real = long double;
  Real p = start.p, v = start.v, a = start.a;
  lo = hi = p;
  for (std::size_t i = 0; i < t.segment_count(); ++i) {
    const Real d = t.segment(i).duration, j = t.segment(i).j;
    const auto at = [&](Real tau) { return p + tau * (v + tau * (a / 2 + tau * j / 6)); };
    for (int k = 1; k <= 64; ++k) {
      const Real x = at(d * k / 64);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    // Where v + a tau + j tau^2 / 2 = 0 inside the segment.
    Real roots[2];
    int n = 0;
    if (j != 0) {
      const Real disc = a * a - 2 * j * v;
      if (disc >= 0) {
        roots[n++] = (-a + std::sqrt(disc)) / j;
        roots[n++] = (-a - std::sqrt(disc)) / j;
      }
    } else if (a != 0) {
      roots[n++] = -v / a;
    }
    for (int k = 0; k < n; ++k) {
      if (roots[k] > 0 && roots[k] < d) {
        lo = std::min(lo, at(roots[k]));
        hi = std::max(hi, at(roots[k]));
      }
    }
    p = at(d);
    v += d * (a + d * j / 2);
    a += d * j;
  }
}

// A range around the start and the target, sometimes tight (margins over several decades of the
// move's scale, or zero), sometimes with the start moving towards a limit.
PositionRange random_range(core::Random& rng, const Case& c, bool tight) {
  const double scale = std::fabs(c.target - c.start.p) +
                       c.limits.v_max * c.limits.v_max / c.limits.a_max;
  const auto margin = [&] {
    if (!tight) return scale * log_uniform(rng, 0.05, 3.0);
    return rng.index(5) == 0 ? 0.0 : scale * log_uniform(rng, 1e-4, 3.0);
  };
  return {std::min(c.start.p, c.target) - margin(), std::max(c.start.p, c.target) + margin()};
}

// The limits a stop-first profile is checked against: its stop is a braking, bounded by d_max
// (when d_max > a_max and the stop at a_max would leave the range), then the move from rest.
Limits stop_first_limits(Limits l) {
  l.a_max = std::max(l.a_max, l.d_max);
  return l;
}

TEST(PositionRange, EveryTrajectoryStaysInsideOrTheStopIsGiven) {
  core::Random rng(2101);
  const int cases = scaled(20000);
  int inside = 0, optimal = 0, stopped_first = 0, impossible = 0;
  for (int i = 0; i < cases; ++i) {
    const Case c = random_case(rng, i % 4 != 3);
    const PositionRange range = random_range(rng, c, true);
    SCOPED_TRACE(::testing::Message() << "case " << i << " " << csv_row(c) << " range ["
                                      << range.q_min << ", " << range.q_max << "]");
    const double tol = 1e-9 * std::max({1.0, std::fabs(range.q_min), std::fabs(range.q_max)});
    Trajectory unconstrained, t;
    ASSERT_TRUE(generate_time_optimal(c.start, c.target, c.limits, unconstrained).ok());
    long double u_lo = 0, u_hi = 0;
    sampled_extremes(unconstrained, c.start, u_lo, u_hi);
    const Status s = generate_time_optimal(c.start, c.target, c.limits, range, t);
    long double lo = 0, hi = 0;
    sampled_extremes(t, c.start, lo, hi);
    if (s.ok()) {
      ++inside;
      EXPECT_GE(lo, range.q_min - tol);
      EXPECT_LE(hi, range.q_max + tol);
      // The time-optimal profile whenever it stays inside (with a margin for the rounding).
      if (u_lo >= range.q_min + tol && u_hi <= range.q_max - tol) {
        ++optimal;
        EXPECT_NEAR(t.duration(), unconstrained.duration(), 1e-12 * unconstrained.duration());
        EXPECT_EQ(check_trajectory(t, c.start, c.target, c.limits), "");
      } else {
        ++stopped_first;
        EXPECT_EQ(check_trajectory(t, c.start, c.target, stop_first_limits(c.limits)), "");
      }
    } else {
      ASSERT_EQ(s.result, Result::PositionLimit) << describe(s);
      ++impossible;
      // The output is the full stop, and it does leave the range where the status says.
      Trajectory stop;
      ASSERT_TRUE(generate_full_stop(c.start, c.limits, stop).ok());
      EXPECT_EQ(t.duration(), stop.duration());
      EXPECT_EQ(t.end().p, stop.end().p);
      const bool above = std::string(s.field) == "q_max";
      EXPECT_TRUE(above || std::string(s.field) == "q_min") << s.field;
      EXPECT_NEAR(s.value, static_cast<double>(above ? hi : lo), tol);
      EXPECT_TRUE(above ? hi > range.q_max - tol : lo < range.q_min + tol);
      // The unconstrained optimum leaves the range too (else it would have been the answer).
      EXPECT_TRUE(u_lo < range.q_min + tol || u_hi > range.q_max - tol);
    }
    if (HasFailure()) break;
  }
  std::printf("%d cases: %d inside (%d time-optimal, %d stop first then move), %d cannot stop "
              "inside (full stop given)\n",
              cases, inside, optimal, stopped_first, impossible);
  EXPECT_GT(stopped_first, 0);
  EXPECT_GT(impossible, 0);
}

TEST(PositionRange, SynchronizedAxesStayInside) {
  core::Random rng(2102);
  const int problems = scaled(3000);
  int ok = 0, limited = 0;
  for (int i = 0; i < problems; ++i) {
    const std::size_t axes = 1 + rng.index(7);
    std::vector<PositionRange> ranges;
    const AxesProblem problem = random_axes(axes, [&] {  // each axis' range drawn after its case
      const Case c = random_case(rng, true);
      ranges.push_back(random_range(rng, c, false));
      return c;
    });
    const std::vector<State>& starts = problem.starts;
    const std::vector<double>& targets = problem.targets;
    const std::vector<Limits>& limits = problem.limits;
    SyncOptions options;
    options.ranges = ranges;
    options.time_step = i % 3 == 0 ? 0.03 : 0.0;
    options.phase = i % 5 == 0;
    std::vector<Trajectory> out(axes);
    SyncResult result;
    const Status s = generate_synchronized(starts, targets, limits, options, out, result);
    if (!s.ok()) {
      ASSERT_EQ(s.result, Result::PositionLimit) << describe(s);
      ++limited;
      continue;
    }
    ++ok;
    for (std::size_t k = 0; k < axes; ++k) {
      long double lo = 0, hi = 0;
      sampled_extremes(out[k], starts[k], lo, hi);
      const double tol =
          1e-9 * std::max({1.0, std::fabs(ranges[k].q_min), std::fabs(ranges[k].q_max)});
      EXPECT_GE(lo, ranges[k].q_min - tol) << "problem " << i << " axis " << k;
      EXPECT_LE(hi, ranges[k].q_max + tol) << "problem " << i << " axis " << k;
      EXPECT_EQ(check_trajectory(out[k], starts[k], targets[k], stop_first_limits(limits[k]),
                                 result.duration),
                "")
          << "problem " << i << " axis " << k << " " << csv_row({starts[k], targets[k], limits[k]});
    }
    if (HasFailure()) break;
  }
  std::printf("%d problems: %d inside, %d with an axis that cannot stop inside\n", problems, ok,
              limited);
}

TEST(PositionRange, BadRangesAndTargetsOutsideAreRefused) {
  const Limits l{1.0, 2.0, 2.0, 10.0};
  Trajectory t;
  Status s = generate_time_optimal({0, 0, 0}, 2.0, l, PositionRange{-1.0, 1.0}, t);
  EXPECT_EQ(s.result, Result::OutsideRange);
  EXPECT_STREQ(s.field, "target");
  s = generate_time_optimal({0, 0, 0}, 0.5, l, PositionRange{1.0, -1.0}, t);
  EXPECT_EQ(s.result, Result::OutsideRange);
  EXPECT_STREQ(s.field, "q_min");
  s = generate_time_optimal({0, 0, 0}, 0.5, l, PositionRange{std::nan(""), 1.0}, t);
  EXPECT_EQ(s.result, Result::NotFinite);
  EXPECT_EQ(t.segment_count(), 0u);  // untouched
  // A start beyond the range: the full stop, and the status says so.
  s = generate_time_optimal({2.0, 0.5, 0}, 0.5, l, PositionRange{-1.0, 1.0}, t);
  EXPECT_EQ(s.result, Result::PositionLimit);
  EXPECT_STREQ(s.field, "q_max");
  EXPECT_NE(describe(s).find("q_max"), std::string::npos);
  EXPECT_EQ(t.info().type, ProfileType::FullStop);
}

// Moving fast towards a target before the full-stop position with the limit at that position:
// the optimum overshoots the target and comes back, within the range; the same with the limit
// at the target forces the stop (at the limit), and the move back.
TEST(PositionRange, OvershootIsReplacedByStopThenMove) {
  const Limits l{1.0, 2.0, 2.0, 10.0};
  const State start{0.0, 1.0, 0.0};
  Trajectory optimum, t;
  ASSERT_TRUE(generate_time_optimal(start, 0.3, l, optimum).ok());
  const double stop_at = stop_position(start, l);
  ASSERT_LT(stop_at, 1.0);
  const PositionRange range{-1.0, std::max(stop_at, 0.3)};
  ASSERT_TRUE(generate_time_optimal(start, 0.3, l, range, t).ok());
  long double lo = 0, hi = 0;
  sampled_extremes(t, start, lo, hi);
  EXPECT_LE(hi, range.q_max + 1e-12);
  EXPECT_GE(t.duration(), optimum.duration());
  EXPECT_EQ(check_trajectory(t, start, 0.3, l), "");
}

}  // namespace
}  // namespace mla::otg
