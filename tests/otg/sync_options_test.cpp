// Discrete durations (a multiple of a time step, e.g. the 30 ms PLC cycle) and phase
// synchronization (every axis on one straight line in joint space), as randomized property
// tests against the independent time-optimal oracle and an independent integration.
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

// k such that duration = k * step, or -1 when it is not a multiple (to 1e-12 relative).
double multiple_of(double duration, double step) {
  const double k = std::round(duration / step);
  return std::fabs(k * step - duration) <= 1e-12 * std::max(1.0, duration) ? k : -1.0;
}

double random_step(core::Random& rng, int i) {
  return i % 3 == 0 ? 0.03 : testing::log_uniform(rng, 1e-3, 1.0);
}

// Single axis: the duration is the smallest multiple of the step not shorter than the oracle's
// time-optimal duration, and the trajectory meets it exactly.
TEST(DiscreteDuration, SingleAxisIsTheSmallestMultipleOfTheStep) {
  core::Random rng(2001);
  const int cases = scaled(4000);
  for (int i = 0; i < cases; ++i) {
    const Case c = random_case(rng, i % 2 == 0);
    const double step = random_step(rng, i);
    Trajectory t;
    const Status s = generate_time_optimal(c.start, c.target, c.limits, step, t);
    ASSERT_TRUE(s.ok()) << describe(s) << " " << csv_row(c);
    const double t_min = oracle(c).duration;
    const double k = multiple_of(t.duration(), step);
    ASSERT_GE(k, 1.0) << "duration " << t.duration() << " step " << step << " " << csv_row(c);
    EXPECT_GE(t.duration(), t_min * (1.0 - 1e-9)) << csv_row(c);
    EXPECT_LT((k - 1.0) * step, t_min * (1.0 + 1e-9)) << "not the smallest multiple "
                                                      << csv_row(c);
    EXPECT_EQ(check_trajectory(t, c.start, c.target, c.limits, k * step), "") << csv_row(c);
    if (HasFailure()) break;
  }
}

// 1-7 synchronized axes, moving starts: the common duration is the smallest multiple of the
// step not shorter than the slowest oracle duration; every axis meets it.
TEST(DiscreteDuration, SynchronizedIsTheSmallestMultipleEveryAxisMeets) {
  core::Random rng(2002);
  const int problems = scaled(1500);
  for (int i = 0; i < problems; ++i) {
    const std::size_t axes = 1 + rng.index(7);
    const AxesProblem problem = random_axes(axes, [&] { return random_case(rng, true); });
    const std::vector<State>& starts = problem.starts;
    const std::vector<double>& targets = problem.targets;
    const std::vector<Limits>& limits = problem.limits;
    double slowest = 0.0;
    for (const Case& c : problem.cases) slowest = std::max(slowest, oracle(c).duration);
    SyncOptions options;
    options.time_step = random_step(rng, i);
    std::vector<Trajectory> out(axes);
    SyncResult result;
    const Status s = generate_synchronized(starts, targets, limits, options, out, result);
    ASSERT_TRUE(s.ok()) << describe(s);
    EXPECT_EQ(result.mode, SyncMode::Time);
    const double k = multiple_of(result.duration, options.time_step);
    ASSERT_GE(k, 1.0) << result.duration << " step " << options.time_step;
    EXPECT_GE(result.duration, slowest * (1.0 - 1e-9));
    EXPECT_LT((k - 1.0) * options.time_step, slowest * (1.0 + 1e-9));
    for (std::size_t a = 0; a < axes; ++a) {
      EXPECT_EQ(check_trajectory(out[a], starts[a], targets[a], limits[a], result.duration), "")
          << "problem " << i << " axis " << a << " " << csv_row({starts[a], targets[a], limits[a]});
    }
    if (HasFailure()) break;
  }
}

TEST(DiscreteDuration, BadStepsAreRefusedNamingTheField) {
  const Limits l{1.0, 2.0, 2.0, 10.0};
  Trajectory t;
  for (const double step : {-0.03, 1e-12, 2e9, std::nan(""), HUGE_VAL}) {
    const Status s = generate_time_optimal({0, 0, 0}, 1.0, l, step, t);
    EXPECT_FALSE(s.ok()) << step;
    EXPECT_STREQ(s.field, "time_step");
    EXPECT_EQ(t.segment_count(), 0u);  // untouched
  }
  std::vector<State> starts(2);
  std::vector<double> targets{1.0, 2.0};
  std::vector<Limits> limits(2, l);
  std::vector<Trajectory> out(2);
  SyncResult result;
  SyncOptions options;
  options.time_step = -1.0;
  EXPECT_STREQ(generate_synchronized(starts, targets, limits, options, out, result).field,
               "time_step");
}

// Largest deviation from the straight line: |(p_i(t) - p_i(0)) - c_i (p_r(t) - p_r(0))| relative
// to the axis' distance (or 1e-6 of its position, whose ulp is 1e-16 of it), and the same for v
// and a relative to their peaks, over the segment boundaries and 400 samples.
double line_deviation(const std::vector<Trajectory>& out, const std::vector<State>& starts,
                      const std::vector<double>& targets, std::size_t ref) {
  const double d_ref = targets[ref] - starts[ref].p;
  double worst = 0.0;
  const double T = out[ref].duration();
  std::vector<double> instants;
  for (int k = 0; k <= 400; ++k) instants.push_back(T * k / 400.0);
  for (std::size_t s = 0; s < out[ref].segment_count(); ++s)
    instants.push_back(out[ref].segment(s).t0);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double c = (targets[i] - starts[i].p) / d_ref;
    // (positions are absolute doubles: their rounding, an ulp of |p|, is not a deviation)
    const double scale = std::max(std::fabs(targets[i] - starts[i].p),
                                  1e-6 * std::max(std::fabs(starts[i].p), std::fabs(targets[i]))) +
                         1e-300;
    for (double t : instants) {
      const Sample r = out[ref].at(t), x = out[i].at(t);
      const double dp = std::fabs((x.p - starts[i].p) - c * (r.p - starts[ref].p)) / scale;
      const double dv =
          std::fabs(x.v - c * r.v) / (std::fabs(c) * out[ref].max_abs_velocity() + 1e-300);
      const double da =
          std::fabs(x.a - c * r.a) / (std::fabs(c) * out[ref].max_abs_acceleration() + 1e-300);
      worst = std::max({worst, dp, c != 0.0 ? dv : 0.0, c != 0.0 ? da : 0.0});
    }
  }
  return worst;
}

// Phase synchronization from rest and from collinear moving starts: every axis on the straight
// line to 1e-9, each within its own limits, the duration the oracle's on the reference problem
// (the largest move under every axis' limits brought onto it); time synchronization is the
// reported fallback for starts that are not collinear.
TEST(PhaseSync, CollinearStartsMoveOnAStraightLine) {
  core::Random rng(2003);
  const int problems = scaled(2000);
  int phase = 0, fallback = 0;
  for (int i = 0; i < problems; ++i) {
    const std::size_t axes = 2 + rng.index(6);
    std::size_t drawn = 0;
    AxesProblem problem = random_axes(axes, [&] {  // starts at rest, every other axis asymmetric
      Case c = random_case(rng, drawn++ % 2 == 0);
      c.start = {c.start.p, 0.0, 0.0};
      return c;
    });
    std::vector<State>& starts = problem.starts;
    std::vector<double>& targets = problem.targets;
    std::vector<Limits>& limits = problem.limits;
    if (i % 7 == 3) targets[0] = starts[0].p;  // an axis that does not move
    const int kind = i % 4;  // 0, 1: at rest; 2: collinear moving start; 3: not collinear
    std::size_t ref = 0;
    for (std::size_t k = 0; k < axes; ++k) {
      if (std::fabs(targets[k] - starts[k].p) > std::fabs(targets[ref] - starts[ref].p)) ref = k;
    }
    // The common limits along the line, per unit of the reference axis.
    const double d_ref = targets[ref] - starts[ref].p;
    Limits common = limits[ref];
    for (std::size_t k = 0; k < axes; ++k) {
      const double c = std::fabs((targets[k] - starts[k].p) / d_ref);
      if (c == 0.0) continue;
      common.v_max = std::min(common.v_max, limits[k].v_max / c);
      common.a_max = std::min(common.a_max, limits[k].a_max / c);
      common.d_max = std::min(common.d_max, limits[k].d_max / c);
      common.j_max = std::min(common.j_max, limits[k].j_max / c);
    }
    if (kind >= 2) {
      // A path velocity and acceleration inside the common limits (about half of them).
      const double sv = 0.5 * common.v_max * rng.uniform(-1.0, 1.0);
      const double sa = 0.5 * std::min({common.a_max, common.d_max,
                                        std::sqrt(common.v_max * common.j_max)}) *
                        rng.uniform(-1.0, 1.0);
      for (std::size_t k = 0; k < axes; ++k) {
        const double c = (targets[k] - starts[k].p) / d_ref;
        starts[k].v = c * sv;
        starts[k].a = c * sa;
      }
      if (kind == 3) starts[(ref + 1) % axes].v += 0.1 * limits[(ref + 1) % axes].v_max;
    }
    SyncOptions options;
    options.phase = true;
    std::vector<Trajectory> out(axes);
    SyncResult result;
    const Status s = generate_synchronized(starts, targets, limits, options, out, result);
    ASSERT_TRUE(s.ok()) << describe(s);
    for (std::size_t a = 0; a < axes; ++a) {
      EXPECT_EQ(check_trajectory(out[a], starts[a], targets[a], limits[a], result.duration), "")
          << "problem " << i << " axis " << a << " mode " << to_string(result.mode) << " "
          << csv_row({starts[a], targets[a], limits[a]});
    }
    if (kind == 3) {
      EXPECT_EQ(result.mode, SyncMode::TimeFallback);
      ++fallback;
    } else {
      ASSERT_EQ(result.mode, SyncMode::Phase) << "problem " << i;
      ++phase;
      EXPECT_LE(line_deviation(out, starts, targets, ref), 1e-9) << "problem " << i;
      const double expected = oracle({starts[ref], targets[ref], common}).duration;
      EXPECT_NEAR(result.duration, expected, 1e-9 * std::max(1.0, expected)) << "problem " << i;
    }
    if (HasFailure()) break;
  }
  std::printf("%d phase-synchronized, %d time-synchronized fallbacks\n", phase, fallback);
}

// Phase synchronization with a time step: on the line, and a multiple of the step.
TEST(PhaseSync, WithATimeStep) {
  const std::vector<State> starts{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {-0.5, 0.0, 0.0}};
  const std::vector<double> targets{0.7, -0.2, 0.4};
  const std::vector<Limits> limits{{1.0, 2.0, 2.0, 10.0}, {0.5, 3.0, 3.0, 20.0},
                                   {2.0, 1.0, 1.0, 5.0}};
  SyncOptions options;
  options.phase = true;
  options.time_step = 0.03;
  std::vector<Trajectory> out(3);
  SyncResult result;
  ASSERT_TRUE(generate_synchronized(starts, targets, limits, options, out, result).ok());
  EXPECT_EQ(result.mode, SyncMode::Phase);
  EXPECT_GE(multiple_of(result.duration, 0.03), 1.0) << result.duration;
  EXPECT_LE(line_deviation(out, starts, targets, 1), 1e-9);
  for (std::size_t a = 0; a < 3; ++a) {
    EXPECT_EQ(check_trajectory(out[a], starts[a], targets[a], limits[a], result.duration), "");
  }
}

}  // namespace
}  // namespace mla::otg
