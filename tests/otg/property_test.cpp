// Randomized properties of the generator over every kind of valid start: inside the limits,
// beyond v_max (with and without acceleration), with a natural velocity beyond v_max, with
// |a| beyond a_max; across scales of the limits and positions, with symmetric and asymmetric
// limits and targets from on the spot to far away (the full-stop position included). Every
// problem must give a trajectory, and each one is checked independently
// (testing::check_trajectory: the jerk integrated, the limits, the target).
// Fixed seeds; 200,000 single-axis cases times MLA_TEST_SCALE (MLA_TEST_SCALE=5: 1e6).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mla/core/random.hpp"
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
using testing::scaled;

enum class StartKind : int { Inside, BeyondVelocity, NaturalBeyond, BeyondAcceleration, Count };

// A well-scaled random problem: limits log-uniform over two decades each around a common
// scale (1e-3 .. 1e3), so that every duration stays far below kMaxDuration.
Case random_problem(core::Random& rng, StartKind kind) {
  Case c;
  const double scale = std::pow(10.0, rng.uniform(-3.0, 3.0));
  Limits& l = c.limits;
  l.v_max = scale * log_uniform(rng, 0.1, 10.0);
  l.a_max = scale * log_uniform(rng, 0.1, 10.0);
  l.d_max = rng.bernoulli(0.5) ? l.a_max : l.a_max * log_uniform(rng, 0.25, 4.0);
  l.j_max = scale * log_uniform(rng, 0.1, 100.0);
  const double V = l.v_max, A = l.a_max, J = l.j_max;
  const auto with_zero = [&](double x) { return rng.bernoulli(0.15) ? 0.0 : x; };
  const auto natural = [&](const State& s) { return s.v + s.a * std::fabs(s.a) / (2.0 * J); };
  State& s = c.start;
  switch (kind) {
    case StartKind::Inside:
      do {
        s.v = with_zero(V * rng.uniform(-1.0, 1.0));
        s.a = with_zero(A * rng.uniform(-1.0, 1.0));
      } while (!testing::starts_inside(s, l, 0.0));
      break;
    case StartKind::BeyondVelocity:  // |v| in (v_max, 3 v_max], any acceleration
      s.v = V * rng.uniform(1.0, 3.0) * (rng.bernoulli(0.5) ? 1.0 : -1.0);
      s.a = with_zero(A * rng.uniform(-1.0, 1.0));
      if (s.v == V) s.v = 1.5 * V;
      break;
    case StartKind::NaturalBeyond:  // |v| <= v_max, but |a| will carry it beyond
      do {
        s.v = with_zero(V * rng.uniform(-1.0, 1.0));
        s.a = A * rng.uniform(-1.0, 1.0);
      } while (!(std::fabs(natural(s)) > V));
      break;
    case StartKind::BeyondAcceleration:  // |a| in (a_max, 3 a_max], |v| up to 2 v_max
      s.v = with_zero(V * rng.uniform(-2.0, 2.0));
      s.a = A * rng.uniform(1.0, 3.0) * (rng.bernoulli(0.5) ? 1.0 : -1.0);
      if (std::fabs(s.a) == A) s.a = 2.0 * A;
      break;
    case StartKind::Count: break;
  }
  // Positions far from the origin too (precision of small moves at large coordinates).
  const double length = V * (V / A + A / J);  // the move's natural length scale
  s.p = length * rng.uniform(-1.0, 1.0) * (rng.bernoulli(0.2) ? 1e3 : 1.0);
  const double r = rng.uniform();
  if (r < 0.05) {
    c.target = s.p;  // on the spot
  } else if (r < 0.10) {
    c.target = stop_position(s, l);  // exactly where the full stop ends
  } else if (r < 0.13) {
    c.target = stop_position(s, l) + length * 1e-7 * rng.uniform(-1.0, 1.0);
  } else {
    c.target = s.p + length * log_uniform(rng, 1e-6, 100.0) * (rng.bernoulli(0.5) ? 1.0 : -1.0);
  }
  return c;
}

struct Tally {
  long cases = 0;
  long failures = 0;
  std::vector<std::string> examples;  // the first few, as `mla otg batch` input lines

  void fail(const Case& c, const std::string& what) {
    ++failures;
    if (examples.size() < 10) examples.push_back(csv_row(c) + "  # " + what);
  }
  void report(const char* name) const {
    std::printf("%s: %ld cases, %ld failures\n", name, cases, failures);
    for (const std::string& e : examples) std::printf("  %s\n", e.c_str());
  }
};

TEST(TimeOptimalProperty, EveryValidStartGivesAValidTrajectory) {
  core::Random rng(20261216);
  const int cases = scaled(200000);
  Tally tally;
  long per_kind[static_cast<int>(StartKind::Count)] = {};
  for (int i = 0; i < cases; ++i) {
    const auto kind = static_cast<StartKind>(i % static_cast<int>(StartKind::Count));
    const Case c = random_problem(rng, kind);
    ++tally.cases;
    ++per_kind[static_cast<int>(kind)];
    Trajectory t;
    const Status status = generate_time_optimal(c.start, c.target, c.limits, t);
    if (!status.ok()) {
      tally.fail(c, describe(status));
      continue;
    }
    if (std::string problem = check_trajectory(t, c.start, c.target, c.limits); !problem.empty()) {
      tally.fail(c, problem);
    }
  }
  tally.report("time-optimal");
  std::printf("  starts: %ld inside, %ld beyond v_max, %ld natural velocity beyond, %ld beyond "
              "a_max\n",
              per_kind[0], per_kind[1], per_kind[2], per_kind[3]);
  EXPECT_EQ(tally.failures, 0);
}

// The full stop from every kind of start: at rest, jerk-limited, |a| <= d_max once under it.
TEST(FullStopProperty, EveryStartStopsWithinTheBrakingLimit) {
  core::Random rng(77);
  const int cases = scaled(50000);
  Tally tally;
  for (int i = 0; i < cases; ++i) {
    const auto kind = static_cast<StartKind>(i % static_cast<int>(StartKind::Count));
    const Case c = random_problem(rng, kind);
    ++tally.cases;
    Trajectory t;
    const Status status = generate_full_stop(c.start, c.limits, t);
    if (!status.ok()) {
      tally.fail(c, describe(status));
      continue;
    }
    // Integrated end at rest; the acceleration, once within d_max, stays within it.
    State m = c.start;
    bool under = std::fabs(m.a) <= c.limits.d_max;
    bool ok = true;
    for (std::size_t k = 0; k < t.segment_count(); ++k) {
      const Segment& seg = t.segment(k);
      const Sample e = integrate(m.p, m.v, m.a, seg.j, seg.duration);
      ok = ok && std::fabs(seg.j) <= c.limits.j_max * (1.0 + 1e-12);
      if (under) ok = ok && std::fabs(e.a) <= c.limits.d_max * (1.0 + 1e-9);
      under = under || std::fabs(e.a) <= c.limits.d_max * (1.0 + 1e-9);
      m = {e.p, e.v, e.a};
    }
    const double v_scale = std::max(c.limits.v_max, std::fabs(c.start.v));
    const double a_scale = std::max(c.limits.a_max, std::fabs(c.start.a));
    ok = ok && std::fabs(m.v) <= 1e-9 * v_scale && std::fabs(m.a) <= 1e-9 * a_scale;
    ok = ok && std::fabs(m.p - t.end().p) <= 1e-9 * (std::fabs(m.p) + v_scale * t.duration());
    if (!ok) tally.fail(c, "full stop: end not at rest, or |a| > d_max, or |j| > j_max");
  }
  tally.report("full stop");
  EXPECT_EQ(tally.failures, 0);
}

// Synchronized moves of 1..7 axes from every kind of start: one common duration, at least the
// slowest axis' time-optimal one, every axis valid; a duration an axis cannot be stretched to
// moves the common one on rather than failing.
TEST(SynchronizedProperty, EveryStartGivesOneCommonDuration) {
  core::Random rng(4711);
  const int cases = scaled(10000);
  Tally tally;
  for (int i = 0; i < cases; ++i) {
    const std::size_t axes = 1 + rng.index(7);
    const AxesProblem drawn = random_axes(axes, [&] {
      return random_problem(rng, static_cast<StartKind>(rng.index(static_cast<int>(StartKind::Count))));
    });
    const std::vector<Case>& problems = drawn.cases;
    const std::vector<State>& starts = drawn.starts;
    const std::vector<double>& targets = drawn.targets;
    const std::vector<Limits>& limits = drawn.limits;
    double slowest = 0.0;
    bool solvable = true;
    for (std::size_t k = 0; k < axes; ++k) {
      Trajectory alone;
      solvable = solvable && generate_time_optimal(starts[k], targets[k], limits[k], alone).ok();
      slowest = std::max(slowest, alone.duration());
    }
    ++tally.cases;
    if (!solvable) {
      tally.fail(problems[0], "an axis has no time-optimal solution");
      continue;
    }
    std::vector<Trajectory> out(axes);
    double duration = 0.0;
    const Status status = generate_synchronized(starts, targets, limits, out, duration);
    if (!status.ok()) {
      tally.fail(problems[std::max(status.axis, 0)], describe(status));
      continue;
    }
    if (!(duration >= slowest * (1.0 - 1e-12))) {
      tally.fail(problems[0], "common duration below the slowest axis'");
      continue;
    }
    for (std::size_t k = 0; k < axes; ++k) {
      const std::string problem =
          check_trajectory(out[k], starts[k], targets[k], limits[k], duration);
      if (!problem.empty()) {
        tally.fail(problems[k], "axis " + std::to_string(k) + ": " + problem);
        break;
      }
    }
  }
  tally.report("synchronized");
  EXPECT_EQ(tally.failures, 0);
}

// Reported reproducers, as regression tests.
TEST(TimeOptimalProperty, AccelerationCarryingBeyondVmaxReachesTheTarget) {
  // v = 0 with a = 2 m/s^2 and v_max = 0.25 m/s: the thesis' recovery alone (jerk -j_max until
  // v = v_max) arrives at -1.84 m/s^2, whose natural velocity -1.09 m/s is beyond -v_max.
  const State start{0.0, 0.0, 2.0};
  const Limits l{.v_max = 0.25, .a_max = 2.25, .d_max = 2.25, .j_max = 1.26};
  Trajectory t;
  const Status s = generate_time_optimal(start, 4.0, l, t);
  ASSERT_TRUE(s.ok()) << describe(s);
  EXPECT_EQ(check_trajectory(t, start, 4.0, l), "");
  // The recovery ends at v_max with the steepest acceleration that is inside:
  // -sqrt(4 j_max v_max), as early as that allows.
  const Sample end_of_recovery = t.at(t.info().recovery_s);
  EXPECT_NEAR(end_of_recovery.v, l.v_max, 1e-12);
  EXPECT_NEAR(end_of_recovery.a, -std::sqrt(4.0 * l.j_max * l.v_max), 1e-12);
}

TEST(SynchronizedProperty, AxisWhoseTargetIsItsStopPositionStopsAndHolds) {
  // Axis 0 moves at v_max towards a target exactly at its full-stop position (any slower
  // profile would overshoot); axis 1 starts at rest and needs longer; axis 2 is at rest on its
  // target.
  const std::vector<State> starts{{0.0, 1.0, 0.0}, {0.0, 0.0, 0.0}, {0.5, 0.0, 0.0}};
  const std::vector<double> targets{1.0, 1.0, 0.5};
  const std::vector<Limits> limits(3, Limits{.v_max = 1, .a_max = 1, .d_max = 1, .j_max = 1});
  std::vector<Trajectory> out(3);
  double duration = 0.0;
  const Status s = generate_synchronized(starts, targets, limits, out, duration);
  ASSERT_TRUE(s.ok()) << describe(s);
  Trajectory slowest;
  ASSERT_TRUE(generate_time_optimal(starts[1], targets[1], limits[1], slowest).ok());
  EXPECT_DOUBLE_EQ(duration, slowest.duration());  // 2 cbrt(4) s: nothing moved it on
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(check_trajectory(out[k], starts[k], targets[k], limits[k], duration), "")
        << "axis " << k;
  }
  // Axis 0: the full stop (2 s) at the target, then a hold.
  EXPECT_EQ(out[0].at(2.0).p, 1.0);
  EXPECT_EQ(out[0].at(2.0).v, 0.0);
  EXPECT_EQ(out[0].at(0.5 * (2.0 + duration)).p, 1.0);
  EXPECT_EQ(out[2].info().type, ProfileType::AtRest);
  // The single-axis form agrees.
  EXPECT_NEAR(earliest_feasible_duration(starts[0], targets[0], limits[0], 3.0), 3.0, 1e-12);
}

}  // namespace
}  // namespace mla::otg
