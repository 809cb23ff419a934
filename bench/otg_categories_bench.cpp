// The trajectory generator's calculation time per category of problem (docs/results.md):
//   build/bench/otg_categories_bench --benchmark_repetitions=5
//     --benchmark_report_aggregates_only=true
// Axis classes: generic SI axes (limits log-uniform over v 0.05-20, a 0.05-50, j 0.05-500, as the
// tests' random cases), the scaled (OLAF) and the full-scale (DCMA) arm in degrees (the limits of
// joints 1-3 of Table 5.5 of the thesis, positions within the joints' travel), a fast robot
// (v 2-10 rad/s, a 10-50 rad/s^2, j 100-5000 rad/s^3). Starts: at rest, moving (a0 = 0), moving
// with an acceleration (inside the limits). One axis, and 3 and 7 synchronized axes drawn from
// every class. Each benchmark solves every problem of its pool (1024, fixed seed) 16 times in a
// row and reports the median over problems of the per-call time (counter median_ns) and the mean
// (mean_ns): every problem counts, none is left out.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <vector>

#include "mla/core/random.hpp"
#include "mla/otg/generator.hpp"
#include "otg_pools.hpp"

namespace {

using namespace mla::otg;
using namespace mla::otg::bench;

constexpr std::size_t kPool = 1024;
constexpr int kRepeats = 16;

// Median and mean over problems of the per-call time [ns] of `solve(i)`, each problem solved
// kRepeats times in a row (timer overhead amortized).
template <class F>
void time_per_problem(benchmark::State& state, std::size_t count, F&& solve) {
  std::vector<double> per_problem(count);
  double median = 0.0, mean = 0.0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < count; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int r = 0; r < kRepeats; ++r) {
        solve(i);
        benchmark::ClobberMemory();
      }
      const auto t1 = std::chrono::steady_clock::now();
      per_problem[i] = std::chrono::duration<double, std::nano>(t1 - t0).count() / kRepeats;
    }
    mean = 0.0;
    for (double x : per_problem) mean += x / static_cast<double>(count);
    std::nth_element(per_problem.begin(), per_problem.begin() + count / 2, per_problem.end());
    median = per_problem[count / 2];
  }
  state.counters["median_ns"] = median;
  state.counters["mean_ns"] = mean;
  state.SetItemsProcessed(state.iterations() * static_cast<long>(count) * kRepeats);
}

void BM_OneAxis(benchmark::State& state, AxisClass c, Start s) {
  mla::core::Random rng(1000 + 10 * static_cast<int>(c) + static_cast<int>(s));
  std::vector<Problem> pool;
  for (std::size_t i = 0; i < kPool; ++i) pool.push_back(draw(rng, c, s));
  Trajectory t;
  time_per_problem(state, pool.size(), [&](std::size_t i) {
    const Problem& p = pool[i];
    benchmark::DoNotOptimize(generate_time_optimal(p.start, p.target, p.limits, t));
    benchmark::DoNotOptimize(t);
  });
}

void BM_Synchronized(benchmark::State& state, std::size_t axes, Start s) {
  mla::core::Random rng(2000 + 10 * static_cast<int>(axes) + static_cast<int>(s));
  std::vector<State> starts;
  std::vector<double> targets;
  std::vector<Limits> limits;
  const std::size_t problems = kPool / 4;
  for (std::size_t i = 0; i < problems * axes; ++i) {
    const Problem p = draw(rng, AxisClass::Any, s);
    starts.push_back(p.start);
    targets.push_back(p.target);
    limits.push_back(p.limits);
  }
  std::vector<Trajectory> out(axes);
  time_per_problem(state, problems, [&](std::size_t i) {
    double duration = 0.0;
    const std::size_t o = i * axes;
    benchmark::DoNotOptimize(generate_synchronized(std::span(starts).subspan(o, axes),
                                                   std::span(targets).subspan(o, axes),
                                                   std::span(limits).subspan(o, axes), out,
                                                   duration));
    benchmark::DoNotOptimize(out.data());
  });
}

#define MLA_ONE_AXIS(cls)                                                               \
  BENCHMARK_CAPTURE(BM_OneAxis, cls##_rest, AxisClass::cls, Start::Rest)                \
      ->Unit(benchmark::kMillisecond);                                                  \
  BENCHMARK_CAPTURE(BM_OneAxis, cls##_moving, AxisClass::cls, Start::Moving)            \
      ->Unit(benchmark::kMillisecond);                                                  \
  BENCHMARK_CAPTURE(BM_OneAxis, cls##_moving_accelerating, AxisClass::cls,              \
                    Start::MovingAccelerating)                                          \
      ->Unit(benchmark::kMillisecond)

MLA_ONE_AXIS(GenericSI);
MLA_ONE_AXIS(ScaledArmDeg);
MLA_ONE_AXIS(FullScaleArmDeg);
MLA_ONE_AXIS(FastRobot);
MLA_ONE_AXIS(Any);

#define MLA_SYNC(n)                                                                          \
  BENCHMARK_CAPTURE(BM_Synchronized, axes##n##_rest, n, Start::Rest)                         \
      ->Unit(benchmark::kMillisecond);                                                       \
  BENCHMARK_CAPTURE(BM_Synchronized, axes##n##_moving, n, Start::Moving)                     \
      ->Unit(benchmark::kMillisecond);                                                       \
  BENCHMARK_CAPTURE(BM_Synchronized, axes##n##_moving_accelerating, n,                       \
                    Start::MovingAccelerating)                                               \
      ->Unit(benchmark::kMillisecond)

MLA_SYNC(3);
MLA_SYNC(7);

}  // namespace
