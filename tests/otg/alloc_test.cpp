// The real-time paths of otg allocate nothing: the generators, sampling, and the online
// generator's reset, update (replanning or not, failing or not) and stop.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include "../alloc_counter.hpp"
#include "mla/otg/filtered.hpp"
#include "mla/otg/generator.hpp"
#include "mla/otg/online.hpp"

namespace mla::otg {
namespace {

constexpr Limits kLimits{.v_max = 1.0, .a_max = 2.0, .d_max = 1.5, .j_max = 10.0};

TEST(Allocation, GeneratorsAndSamplingAllocateNothing) {
  // Storage set up before counting.
  Trajectory t, fixed, stop;
  FilteredTrajectory filtered;
  std::array<State, 3> starts{State{0.0, 0.5, 1.0}, State{1.0, 2.0, -3.0}, State{}};
  std::array<double, 3> targets{2.0, -1.0, 0.5};
  std::array<Limits, 3> limits{kLimits, kLimits, kLimits};
  std::array<Trajectory, 3> sync;
  double duration = 0.0, sum = 0.0;
  bool all_ok = true;
  long count = 0;
  {
    mla::test::AllocationScope scope;
    all_ok = all_ok && generate_time_optimal(starts[0], targets[0], kLimits, t).ok();
    all_ok = all_ok && generate_time_optimal(starts[1], targets[1], kLimits, t).ok();  // recovery
    all_ok = all_ok && generate_full_stop(starts[1], kLimits, stop).ok();
    all_ok = all_ok &&
             generate_time_fixed(starts[0], targets[0], kLimits, 2.0 * t.duration() + 1.0, fixed)
                 .ok();
    sum += earliest_feasible_duration(starts[0], targets[0], kLimits, 3.0);
    all_ok = all_ok && generate_synchronized(starts, targets, limits, sync, duration).ok();
    // Discrete durations and phase synchronization (at rest: it applies; moving: the fallback).
    all_ok = all_ok && generate_time_optimal(starts[0], targets[0], kLimits, 0.03, fixed).ok();
    SyncResult result;
    const SyncOptions discrete_phase{.time_step = 0.03, .phase = true};
    const std::array<State, 3> at_rest{State{0.0, 0.0, 0.0}, State{1.0, 0.0, 0.0}, State{}};
    all_ok = all_ok &&
             generate_synchronized(at_rest, targets, limits, discrete_phase, sync, result).ok() &&
             result.mode == SyncMode::Phase;
    all_ok = all_ok &&
             generate_synchronized(starts, targets, limits, discrete_phase, sync, result).ok() &&
             result.mode == SyncMode::TimeFallback;
    // Position ranges: inside, and the stop when it cannot stay inside.
    const std::array<PositionRange, 3> ranges{PositionRange{-1.0, 2.5}, PositionRange{-1.5, 10.0},
                                              PositionRange{-1.0, 1.0}};
    all_ok = all_ok && generate_synchronized(starts, targets, limits,
                                             SyncOptions{.ranges = ranges}, sync, result)
                           .ok();
    all_ok = all_ok && generate_time_optimal(starts[1], targets[1], kLimits,
                                             PositionRange{-1.0, 1.05}, fixed)
                               .result == Result::PositionLimit;
    all_ok = all_ok && generate_filtered(starts[2], 1.0, kLimits,
                                         {JerkPattern::SineSquared, 0.0, 0.0}, filtered)
                           .ok();
    // An error path too.
    all_ok = all_ok && !generate_time_optimal(starts[0], std::numeric_limits<double>::quiet_NaN(),
                                              kLimits, t)
                            .ok();
    Sampler sampler(fixed);
    for (int k = 0; k <= 100; ++k) {
      const double time = fixed.duration() * k / 100.0;
      sum += t.at(time).p + sampler.at(time).v + filtered.at(time).a + sync[1].at(time).p;
    }
    sum += t.max_abs_velocity() + t.max_abs_acceleration() + t.max_abs_jerk();
    count = scope.count();
  }
  EXPECT_TRUE(all_ok);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(count, 0);
}

TEST(Allocation, OnlineGeneratorAllocatesNothing) {
  for (const bool synchronize : {false, true}) {
    OnlineGenerator gen(3, 0.01, synchronize);  // (the constructor may allocate: not counted)
    const std::array<State, 3> s0{State{0.0, 0.1, 0.0}, State{}, State{1.0, -0.2, 0.5}};
    std::array<double, 3> targets{1.0, -0.5, 0.2};
    std::array<Limits, 3> limits{kLimits, kLimits, kLimits};
    std::array<Limits, 3> bad = limits;
    bad[2].a_max = -1.0;
    std::array<Sample, 3> out{};
    bool expected_outcomes = true;
    long count = 0;
    {
      mla::test::AllocationScope scope;
      expected_outcomes = expected_outcomes && gen.reset(s0).ok();
      for (int k = 0; k < 300; ++k) {
        if (k % 50 == 0) targets[k % 3] = -targets[k % 3];  // replans
        if (k == 120) limits[0].v_max = 0.5;                // a lowered limit: recovery
        expected_outcomes = expected_outcomes && gen.update(targets, limits, out).ok();
      }
      expected_outcomes = expected_outcomes && !gen.update(targets, bad, out).ok();  // fails
      expected_outcomes = expected_outcomes && gen.stop(limits).ok();
      for (int k = 0; k < 50; ++k) {
        expected_outcomes = expected_outcomes && gen.update(targets, limits, out).ok();
      }
      gen.release_stop();
      expected_outcomes = expected_outcomes && gen.update(targets, limits, out).ok();
      count = scope.count();
    }
    EXPECT_TRUE(expected_outcomes) << "synchronize " << synchronize;
    EXPECT_EQ(count, 0) << "synchronize " << synchronize;
    EXPECT_TRUE(std::isfinite(out[0].p));
  }
}

}  // namespace
}  // namespace mla::otg
