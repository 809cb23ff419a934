// One predictive-planning solve (H = 10, one joint), warm-started as in the pursuit loop.
//   build/bench/plan_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "mla/otg/generator.hpp"
#include "mla/plan/predictive_planner.hpp"

namespace {

void BM_PlanSolveH10(benchmark::State& state) {
  using namespace mla;
  plan::PlannerOptions options;
  options.horizon = 10;
  options.planning_period_s = 0.4;
  options.max_solve_s = 1.0;  // no time cap in the benchmark: measure the solve itself
  plan::PredictivePlanner planner(options);
  const otg::Limits limits{0.05, 0.05, 0.05, 0.1};
  otg::State q{};
  std::vector<double> w(10);
  double t = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < 10; ++i) w[i] = 0.08 * std::sin(0.45 * (t + (i + 1) * 0.4));
    const plan::PlanResult r = planner.plan(q, limits, w);
    state.PauseTiming();
    otg::Trajectory traj;
    if (!otg::generate_time_optimal(q, r.setpoint, limits, traj).ok()) {
      state.SkipWithError("the generator refused the set-point");
      break;
    }
    const otg::Sample s = traj.at(0.4);
    q = {s.p, s.v, s.a};
    t += 0.4;
    state.ResumeTiming();
  }
}
BENCHMARK(BM_PlanSolveH10)->Unit(benchmark::kMicrosecond);

// The distribution of the solve times over a 30 min pursuit of a DCMA joint (median, p99, max as
// counters, in microseconds): the bound is on the 99th percentile.
void BM_PlanSolveH10Percentiles(benchmark::State& state) {
  using namespace mla;
  plan::PlannerOptions options;
  options.horizon = 10;
  options.planning_period_s = 0.81;
  options.max_solve_s = 1.0;
  const otg::Limits limits{0.105, 0.007, 0.007, 0.005};  // DCMA alpha (Table 5.5), rad
  std::vector<double> times;
  for (auto _ : state) {
    plan::PredictivePlanner planner(options);
    otg::State q{0.3, 0.0, 0.0};
    std::vector<double> w(10);
    times.clear();
    for (int k = 0; k < 2200; ++k) {
      const double t = 0.81 * k;
      for (int i = 0; i < 10; ++i) w[i] = 0.3 + 0.05 * std::sin(0.207 * (t + (i + 1) * 0.81));
      const plan::PlanResult r = planner.plan(q, limits, w);
      times.push_back(1e6 * r.solve_s);
      otg::Trajectory traj;
      if (!otg::generate_time_optimal(q, r.setpoint, limits, traj).ok()) {
        state.SkipWithError("the generator refused the set-point");
        return;
      }
      const otg::Sample s = traj.at(0.81);
      q = {s.p, s.v, s.a};
    }
  }
  std::sort(times.begin(), times.end());
  state.counters["median_us"] = times[times.size() / 2];
  state.counters["p99_us"] = times[times.size() * 99 / 100];
  state.counters["max_us"] = times.back();
}
BENCHMARK(BM_PlanSolveH10Percentiles)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
