// The hydraulic joints' real-time paths: one controller period (30 ms, 30 plant steps) of the
// plant alone, and of the closed loop sim::HydraulicJoints (controllers, loads from mla::dyn,
// plant, encoders). Real-time factor = 0.03 s / time per iteration.
#include <benchmark/benchmark.h>

#include <cmath>

#include "mla/joint/plant.hpp"
#include "mla/kin/arm_file.hpp"
#include "mla/sim/hydraulic_joints.hpp"

namespace {

using namespace mla;

void BM_PlantPeriod(benchmark::State& state) {
  const kin::ArmModel arm = kin::load_builtin_loading_arm("olaf");
  joint::Plant plant(*arm.hydraulics, 1, arm.source);
  double t = 0.0;
  for (auto _ : state) {
    const double u = 0.1 * std::sin(t);
    benchmark::DoNotOptimize(plant.step({u, -u, u}, {10.0, 0.0, 0.0}, 0.03));
    benchmark::DoNotOptimize(plant.read_encoders());
    t += 0.03;
  }
}
BENCHMARK(BM_PlantPeriod);

void BM_HydraulicJointsPeriod(benchmark::State& state) {
  const kin::ArmModel arm = kin::load_builtin_loading_arm(state.range(0) == 0 ? "olaf" : "dcma");
  sim::HydraulicJoints joints(arm, 0.03, 1);
  std::array<otg::State, 4> start{};
  joints.reset(start);
  std::array<otg::Sample, 4> ref{};
  double t = 0.0;
  for (auto _ : state) {
    for (int j = 0; j < 4; ++j) {
      ref[j] = {0.05 * std::sin(0.3 * t), 0.015 * std::cos(0.3 * t), -0.0045 * std::sin(0.3 * t), 0.0};
    }
    benchmark::DoNotOptimize(joints.step(ref, 0.03));
    t += 0.03;
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(0.03 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_HydraulicJointsPeriod)->Arg(0)->Arg(1);

}  // namespace
