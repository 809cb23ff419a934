// Benchmarks of the sea module (docs/sea.md "Measured").
//   BM_Synthesize3h: a 3 h record at 0.02 s (540,000 samples) of both vessels (12 motion
//     channels with first and second derivatives, eta) plus the exact relative pose 0_P_m with
//     its derivatives; the budget is 0.5 s. Arg 0: parametric vessels, 1: also r_P_0 and
//     r_P_m; BM_Synthesize3hWamit: the WAMIT vessels (when MLA_DATA_DIR points at the data).
//   BM_StreamingSample: one real-time sample (400 components).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "mla/sea/synthesis.hpp"

namespace {

using namespace mla::sea;

void BM_Synthesize3h(benchmark::State& state) {
  const Scene scene = reference_scene();
  SynthesisOptions o;  // 10800 s at 0.02 s
  o.reference_poses = state.range(0) != 0;
  for (auto _ : state) {
    MotionRecord r = synthesize_record(scene, o, 1);
    benchmark::DoNotOptimize(r.relative.dof[2].value.data());
  }
  state.SetLabel(o.reference_poses ? "parametric, with r_P_0 and r_P_m" : "parametric");
}
BENCHMARK(BM_Synthesize3h)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Synthesize3hWamit(benchmark::State& state) {
  const char* dir = std::getenv("MLA_DATA_DIR");
  if (dir == nullptr || !std::filesystem::is_directory(std::filesystem::path(dir) / "wamit")) {
    state.SkipWithError("MLA_DATA_DIR does not point at the shared data");
    return;
  }
  const Scene scene = reference_scene(VesselModelSource::Wamit, dir);
  SynthesisOptions o;
  o.reference_poses = false;
  for (auto _ : state) {
    MotionRecord r = synthesize_record(scene, o, 1);
    benchmark::DoNotOptimize(r.relative.dof[2].value.data());
  }
}
BENCHMARK(BM_Synthesize3hWamit)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StreamingSample(benchmark::State& state) {
  const Scene scene = reference_scene();
  const StreamingMotionGenerator g(scene, {}, 1);
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(g.sample(t));
    t += 0.03;
  }
}
BENCHMARK(BM_StreamingSample);

}  // namespace
