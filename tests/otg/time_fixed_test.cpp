// Time-fixed trajectories and axis synchronization (thesis Sec. 4.4), and the full stop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mla/otg/generator.hpp"
#include "test_support.hpp"

namespace mla::otg {
namespace {

using testing::AxesProblem;
using testing::Case;
using testing::expect_valid;
using testing::random_axes;
using testing::random_case;
using testing::scaled;

TEST(TimeFixed, StretchedDurationsAreMetExactly) {
  core::Random rng(7);
  const int cases = scaled(20000);
  int infeasible = 0, scaled_by_stages = 0;
  for (int i = 0; i < cases; ++i) {
    const Case c = random_case(rng, i % 2 == 0);
    Trajectory optimal;
    ASSERT_TRUE(generate_time_optimal(c.start, c.target, c.limits, optimal).ok());
    const double wanted = optimal.duration() * rng.uniform(1.0, 4.0);
    const double feasible = earliest_feasible_duration(c.start, c.target, c.limits, wanted);
    ASSERT_GE(feasible, wanted) << "case " << i << " start (" << c.start.p << ", " << c.start.v
                                << ", " << c.start.a << ") target " << c.target << " limits "
                                << c.limits.v_max << " " << c.limits.a_max << " "
                                << c.limits.d_max << " " << c.limits.j_max << " optimal "
                                << optimal.duration() << " " << to_string(optimal.info().type);
    EXPECT_EQ(feasible, wanted);  // every duration from the optimum on is feasible
    Trajectory t;
    const Status s = generate_time_fixed(c.start, c.target, c.limits, feasible, t);
    ASSERT_TRUE(s.ok()) << describe(s) << " case " << i << " start (" << c.start.p << ", "
                        << c.start.v << ", " << c.start.a << ") target " << c.target
                        << " limits " << c.limits.v_max << " " << c.limits.a_max << " "
                        << c.limits.d_max << " " << c.limits.j_max << " optimal "
                        << optimal.duration() << " " << to_string(optimal.info().type);
    EXPECT_NEAR(t.duration(), feasible, 1e-9 * feasible);
    expect_valid(t, c.start, c.target, c.limits);
    scaled_by_stages += t.info().stage_scaling ? 1 : 0;
    infeasible += t.info().hold_s > 0.0 ? 1 : 0;
    if (HasFailure()) break;
  }
  std::printf("%d cases, %d arrive early and hold (no hold-free profile), %d solved "
              "by the thesis' stage scaling (eqs. 4.24-4.29), the others by lowering vr\n",
              cases, infeasible, scaled_by_stages);
}

// Moving starts stretched to a longer duration, as the synchronization does for every axis but
// the slowest: the stage scaling (with its branches ar < a0 and ar < 0) gives most profiles, and
// whenever generate_time_fixed succeeds, earliest_feasible_duration agrees that it does.
TEST(TimeFixed, StageScalingCoversMovingStarts) {
  core::Random rng(31);
  const int cases = scaled(20000);
  int solved = 0, scaled_by_stages = 0;
  for (int i = 0; i < cases; ++i) {
    Case c = random_case(rng, true);
    if (c.start.v == 0.0 && c.start.a == 0.0) continue;
    Trajectory optimal;
    ASSERT_TRUE(generate_time_optimal(c.start, c.target, c.limits, optimal).ok());
    const double wanted = optimal.duration() * rng.uniform(1.0, 3.0);
    Trajectory t;
    if (!generate_time_fixed(c.start, c.target, c.limits, wanted, t).ok()) continue;
    SCOPED_TRACE(::testing::Message()
                 << "case " << i << " start (" << c.start.p << ", " << c.start.v << ", "
                 << c.start.a << ") target " << c.target << " duration " << wanted);
    ++solved;
    scaled_by_stages += t.info().stage_scaling ? 1 : 0;
    EXPECT_NEAR(t.duration(), wanted, 1e-9 * wanted);
    expect_valid(t, c.start, c.target, c.limits);
    EXPECT_EQ(earliest_feasible_duration(c.start, c.target, c.limits, wanted), wanted);
    if (HasFailure()) break;
  }
  std::printf("%d moving starts stretched, %d by the stage scaling\n", solved, scaled_by_stages);
  EXPECT_GE(scaled_by_stages, 0.85 * solved);
}

// A tiny move from a fast start stretched over half an hour: the pieces are held so long that
// an acceleration residue of a few ulps would miss the target (the stage scaling checks it).
TEST(TimeFixed, LongStretchOfATinyMoveEndsOnTarget) {
  const State start{0.72635063060970451, 1.4756410636792059, -8.6019183098668091};
  const double target = 0.71190323304276804;
  const Limits l{3.2279645051636798, 20.65066922404359, 20.65066922404359, 53.078132073626954};
  Trajectory t;
  ASSERT_TRUE(generate_time_fixed(start, target, l, 1671.7721463120213, t).ok());
  EXPECT_NEAR(t.duration(), 1671.7721463120213, 1e-9 * 1671.8);
  expect_valid(t, start, target, l);
}

TEST(TimeFixed, RestToRestEveryLongerDurationIsFeasible) {
  const Limits l{1.0, 2.0, 2.0, 10.0};
  Trajectory optimal;
  ASSERT_TRUE(generate_time_optimal({0, 0, 0}, 3.0, l, optimal).ok());
  for (double factor : {1.0, 1.001, 1.1, 2.0, 10.0, 100.0}) {
    const double d = optimal.duration() * factor;
    EXPECT_DOUBLE_EQ(earliest_feasible_duration({0, 0, 0}, 3.0, l, d), d);
    Trajectory t;
    ASSERT_TRUE(generate_time_fixed({0, 0, 0}, 3.0, l, d, t).ok());
    EXPECT_NEAR(t.duration(), d, 1e-12 * d);
    expect_valid(t, {0, 0, 0}, 3.0, l);
    EXPECT_LE(std::fabs(t.info().cruise_velocity), l.v_max);
  }
}

TEST(TimeFixed, ShorterThanOptimalIsRejected) {
  const Limits l{1.0, 2.0, 2.0, 10.0};
  Trajectory optimal, t;
  ASSERT_TRUE(generate_time_optimal({0, 0, 0}, 3.0, l, optimal).ok());
  const Status s = generate_time_fixed({0, 0, 0}, 3.0, l, 0.9 * optimal.duration(), t);
  EXPECT_EQ(s.result, Result::InvalidDuration);
  EXPECT_STREQ(s.field, "duration");
  EXPECT_EQ(generate_time_fixed({0, 0, 0}, 3.0, l, NAN, t).result, Result::InvalidDuration);
}

TEST(Synchronized, AllAxesEndTogetherAtTheSlowestDuration) {
  core::Random rng(99);
  const int cases = scaled(3000);
  for (int i = 0; i < cases; ++i) {
    const std::size_t axes = 1 + rng.index(7);
    const AxesProblem problem = random_axes(axes, [&] { return random_case(rng, true); });
    const std::vector<State>& starts = problem.starts;
    const std::vector<double>& targets = problem.targets;
    const std::vector<Limits>& limits = problem.limits;
    double slowest = 0.0;
    for (const Case& c : problem.cases) {
      Trajectory alone;
      ASSERT_TRUE(generate_time_optimal(c.start, c.target, c.limits, alone).ok());
      slowest = std::max(slowest, alone.duration());
    }
    std::vector<Trajectory> out(axes);
    double duration = 0.0;
    const Status s = generate_synchronized(starts, targets, limits, out, duration);
    ASSERT_TRUE(s.ok()) << describe(s);
    EXPECT_GE(duration, slowest * (1.0 - 1e-12));
    for (std::size_t k = 0; k < axes; ++k) {
      SCOPED_TRACE(::testing::Message() << "case " << i << " axis " << k << " start ("
                   << starts[k].p << ", " << starts[k].v << ", " << starts[k].a << ") target "
                   << targets[k] << " limits " << limits[k].v_max << " " << limits[k].a_max
                   << " " << limits[k].j_max << " duration " << duration << " type "
                   << to_string(out[k].info().type));
      EXPECT_NEAR(out[k].duration(), duration, 1e-9 * duration) << "axis " << k;
      expect_valid(out[k], starts[k], targets[k], limits[k]);
    }
    if (HasFailure()) break;
  }
}

TEST(Synchronized, SevenAxisRestToRestUsesSlowestDuration) {
  std::vector<State> starts(7);
  std::vector<double> targets{0.5, -1.0, 2.0, 0.1, 0.0, -0.3, 1.2};
  std::vector<Limits> limits(7, Limits{1.5, 3.0, 3.0, 15.0});
  double slowest = 0.0;
  for (std::size_t k = 0; k < 7; ++k) {
    Trajectory t;
    ASSERT_TRUE(generate_time_optimal(starts[k], targets[k], limits[k], t).ok());
    slowest = std::max(slowest, t.duration());
  }
  std::vector<Trajectory> out(7);
  double duration = 0.0;
  ASSERT_TRUE(generate_synchronized(starts, targets, limits, out, duration).ok());
  EXPECT_NEAR(duration, slowest, 1e-12);
  for (std::size_t k = 0; k < 7; ++k) {
    expect_valid(out[k], starts[k], targets[k], limits[k]);
    if (out[k].info().type == ProfileType::TimeFixed) {
      EXPECT_TRUE(out[k].info().stage_scaling) << "axis " << k;  // eqs. 4.24-4.29 apply
    }
  }
  EXPECT_EQ(out[4].info().type, ProfileType::AtRest);  // an axis already there holds
}

TEST(FullStop, ShortestStopFromRandomStates) {
  core::Random rng(5);
  const int cases = scaled(20000);
  for (int i = 0; i < cases; ++i) {
    const Case c = random_case(rng, true);
    Trajectory stop;
    ASSERT_TRUE(generate_full_stop(c.start, c.limits, stop).ok());
    const State end = stop.end();
    expect_valid(stop, c.start, end.p, c.limits);
    // The stop is the time-optimal move to its own end point (no faster way to rest there)
    // and it ends at the full-stop position of eq. 4.14.
    Trajectory to_stop_point;
    ASSERT_TRUE(generate_time_optimal(c.start, end.p, c.limits, to_stop_point).ok());
    EXPECT_NEAR(stop.duration(), to_stop_point.duration(), 1e-9 * (1.0 + stop.duration()));
    EXPECT_NEAR(end.p, stop_position(c.start, c.limits), 1e-9 * (1.0 + std::fabs(end.p)));
    if (HasFailure()) break;
  }
}

TEST(FullStop, BrakesAtDmaxFromOutsideTheLimits) {
  const Limits l{1.0, 2.0, 1.0, 5.0};
  const State start{0.0, 3.0, 2.0};  // faster than v_max and accelerating beyond d_max
  Trajectory stop;
  ASSERT_TRUE(generate_full_stop(start, l, stop).ok());
  // At rest at the end of the integrated segments (end() is set to rest by construction).
  ASSERT_GT(stop.segment_count(), 0u);
  const Segment& last = stop.segment(stop.segment_count() - 1);
  const Sample e = integrate(last.p, last.v, last.a, last.j, last.duration);
  EXPECT_NEAR(e.v, 0.0, 1e-12);
  EXPECT_NEAR(e.a, 0.0, 1e-12);
  EXPECT_NEAR(e.p, stop.end().p, 1e-12);
  EXPECT_LE(stop.max_abs_jerk(), l.j_max * (1 + 1e-12));
  // After the first ramp brings |a| under d_max, it never exceeds d_max again.
  for (double t = 0.2 / l.j_max + (2.0 - 1.0) / l.j_max; t < stop.duration(); t += 1e-3) {
    EXPECT_LE(std::fabs(stop.at(t).a), l.d_max * (1 + 1e-12));
  }
}

}  // namespace
}  // namespace mla::otg
