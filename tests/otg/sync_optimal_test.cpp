// Synchronization optimality: the synchronized duration is the earliest duration every axis can
// meet with a jerk-limited profile, i.e. the slowest axis' time-optimal duration (an axis at rest
// on its target at some instant can be at rest there at any later one, so each axis meets every
// duration from its own optimum on). Checked against the independent oracle of the time-optimal
// duration (time_optimal_oracle.hpp) and by integrating every axis' jerk independently.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "mla/otg/generator.hpp"
#include "test_support.hpp"
#include "time_optimal_oracle.hpp"

namespace mla::otg {
namespace {

using testing::AxesProblem;
using testing::Case;
using testing::check_trajectory;
using testing::csv_row;
using testing::oracle;
using testing::random_axes;
using testing::random_case;
using testing::scaled;

// The 3-axis problem (moving starts) on which the synchronization used to wait for an axis'
// "earliest feasible" duration, 1.7376 s, although every axis can meet the slowest one's optimum.
TEST(SyncOptimal, ThreeAxisMovingStartsSynchronizeAtTheSlowestOptimum) {
  const std::vector<State> starts{
      {-0.16539043468683948, 0.15342331514498286, -0.14778679058369928},
      {-0.27538358927496787, 0.64522633692286813, 0.3139657427337893},
      {0.0013661834862631838, -0.10939225152575612, -0.089862374347109225}};
  const std::vector<double> targets{-0.15469037377503009, 0.28699883206119958,
                                    0.001478224914523156};
  const std::vector<Limits> limits{
      {0.99708389428014144, 1.3182337856381705, 1.3182337856381705, 0.52498519894209628},
      {1.4323975625695538, 1.2235758868854072, 1.2235758868854072, 1.8048631884650006},
      {0.76384843274103165, 1.0094526295864477, 1.0094526295864477, 0.91903758796108859}};
  std::vector<Trajectory> out(3);
  double duration = 0.0;
  ASSERT_TRUE(generate_synchronized(starts, targets, limits, out, duration).ok());
  EXPECT_NEAR(duration, 1.71540621605, 1e-11);
  for (std::size_t k = 0; k < 3; ++k) {
    const double alone = oracle({starts[k], targets[k], limits[k]}, 4000).duration;
    if (k == 0) {
      EXPECT_NEAR(alone, duration, 1e-9);  // the slowest axis
    } else {
      EXPECT_LT(alone, duration - 0.05);
    }
    EXPECT_EQ(check_trajectory(out[k], starts[k], targets[k], limits[k], duration), "")
        << "axis " << k;
  }
}

// A moving start (v0 != 0, with or without acceleration) inside the limits.
Case moving_case(core::Random& rng) {
  for (;;) {
    const Case c = random_case(rng, true);
    if (c.start.v != 0.0) return c;
  }
}

// Random moving-start problems of 2-7 axes: the duration is the largest oracle duration to 1e-9,
// and every axis meets it exactly with a valid trajectory. 10,000 problems (times
// MLA_TEST_SCALE: 1e5 at 10, 1e6 at 100).
TEST(SyncOptimal, MatchesTheOracleOnRandomMovingStarts) {
  core::Random rng(1901);
  const int problems = scaled(10000);
  int with_hold = 0, axes_total = 0, hold_free_optimal = 0;
  double worst = 0.0;
  for (int i = 0; i < problems; ++i) {
    const std::size_t axes = 2 + rng.index(6);
    const AxesProblem drawn = random_axes(axes, [&] { return moving_case(rng); });
    const std::vector<State>& starts = drawn.starts;
    const std::vector<double>& targets = drawn.targets;
    const std::vector<Limits>& limits = drawn.limits;
    std::vector<double> alone(axes);
    for (std::size_t k = 0; k < axes; ++k) {
      Trajectory t;
      ASSERT_TRUE(generate_time_optimal(starts[k], targets[k], limits[k], t).ok());
      alone[k] = t.duration();
    }
    // The oracle (slow) on the axes that can be the slowest: those within 1 % of the slowest
    // generated duration (otg_time_optimal_test checks every duration against it to 1e-9).
    const double slowest = *std::max_element(alone.begin(), alone.end());
    double expected = 0.0;
    for (std::size_t k = 0; k < axes; ++k) {
      if (alone[k] >= 0.99 * slowest) {
        expected = std::max(expected, oracle({starts[k], targets[k], limits[k]}).duration);
      }
    }
    std::vector<Trajectory> out(axes);
    double duration = 0.0;
    const Status s = generate_synchronized(starts, targets, limits, out, duration);
    ASSERT_TRUE(s.ok()) << describe(s) << " problem " << i;
    const double gap = std::fabs(duration - expected) / std::max(1.0, expected);
    worst = std::max(worst, gap);
    EXPECT_LE(gap, 1e-9) << "problem " << i << ": duration " << duration << ", oracle "
                         << expected;
    for (std::size_t k = 0; k < axes; ++k) {
      ++axes_total;
      const std::string problem = check_trajectory(out[k], starts[k], targets[k], limits[k],
                                                   duration);
      EXPECT_EQ(problem, "") << "problem " << i << " axis " << k << ": "
                             << csv_row({starts[k], targets[k], limits[k]});
      if (out[k].info().hold_s > 0.0) ++with_hold;
      if (out[k].info().hold_s == 0.0 && out[k].info().type != ProfileType::TimeFixed) {
        ++hold_free_optimal;
      }
    }
    if (HasFailure()) break;
  }
  std::printf("%d problems, %d axes (%d at their own optimum), %d arrive early and hold; worst "
              "relative gap to the oracle %.3g\n",
              problems, axes_total, hold_free_optimal, with_hold, worst);
}

// Single-axis form: every requested duration from the optimum on is met exactly.
TEST(SyncOptimal, EveryDurationFromTheOptimumOnIsFeasible) {
  core::Random rng(1902);
  const int cases = scaled(10000);
  for (int i = 0; i < cases; ++i) {
    const Case c = moving_case(rng);
    Trajectory optimal;
    ASSERT_TRUE(generate_time_optimal(c.start, c.target, c.limits, optimal).ok());
    const double t_min = optimal.duration();
    // Durations just above the optimum (where the blocked intervals of the hold-free profile
    // families lie) and beyond.
    const double wanted =
        t_min * (1.0 + (i % 2 ? rng.uniform(1e-6, 0.05) : rng.uniform(0.0, 2.0)));
    EXPECT_DOUBLE_EQ(earliest_feasible_duration(c.start, c.target, c.limits, wanted), wanted)
        << csv_row(c);
    Trajectory t;
    const Status s = generate_time_fixed(c.start, c.target, c.limits, wanted, t);
    ASSERT_TRUE(s.ok()) << describe(s) << " " << csv_row(c) << " duration " << wanted;
    EXPECT_EQ(check_trajectory(t, c.start, c.target, c.limits, wanted), "") << csv_row(c);
    if (HasFailure()) break;
  }
}

}  // namespace
}  // namespace mla::otg
