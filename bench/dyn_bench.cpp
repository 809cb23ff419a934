// Arm dynamics benchmarks: one recursive Newton-Euler pass, one split (M, V, G, B, each by its
// own passes), the free joints' accelerations and one RK4 step of the Style 80, for the 7-axis
// iiwa and the loading arms, on a pool of random states on a moving deck (rates, accelerations
// and base motion all non-zero). Run: build/bench/dyn_bench
#include <benchmark/benchmark.h>

#include <vector>

#include "mla/core/random.hpp"
#include "mla/dyn/arms.hpp"
#include "mla/kin/arm_file.hpp"

namespace {

using namespace mla;

struct State {
  dyn::Coordinates q, qd, qdd;
  dyn::BaseMotion base;
};

const dyn::Multibody& model(int which) {
  static const dyn::Multibody iiwa = dyn::serial_multibody(kin::load_builtin_serial_arm("iiwa"));
  static const dyn::Multibody dcma = dyn::loading_arm_multibody(kin::load_builtin_loading_arm("dcma"));
  static const dyn::Multibody olaf = dyn::loading_arm_multibody(kin::load_builtin_loading_arm("olaf"));
  return which == 0 ? iiwa : which == 1 ? dcma : olaf;
}

const char* label(int which) { return which == 0 ? "iiwa (7 joints)" : which == 1 ? "dcma (5 coordinates, 7 bodies)" : "olaf"; }

// 256 states: joints over +-1 rad, rates +-0.5 rad/s, accelerations +-1 rad/s^2, a deck that
// rolls and heaves (omega 0.05 rad/s, omegadot 0.02 rad/s^2, 1 m/s^2, gravity tilted 5 deg).
std::vector<State> pool(int n) {
  core::Random rng(42);
  std::vector<State> v;
  for (int i = 0; i < 256; ++i) {
    State s;
    s.q = dyn::Coordinates(n);
    s.qd = dyn::Coordinates(n);
    s.qdd = dyn::Coordinates(n);
    for (int k = 0; k < n; ++k) {
      s.q[k] = rng.uniform(-1.0, 1.0);
      s.qd[k] = rng.uniform(-0.5, 0.5);
      s.qdd[k] = rng.uniform(-1.0, 1.0);
    }
    for (int a = 0; a < 3; ++a) {
      s.base.omega_rad_s[a] = rng.uniform(-0.05, 0.05);
      s.base.omega_dot_rad_s2[a] = rng.uniform(-0.02, 0.02);
      s.base.origin_accel_m_s2[a] = rng.uniform(-1.0, 1.0);
    }
    s.base.gravity_m_s2 = Eigen::Vector3d(0.85, -0.1, -9.77);
    v.push_back(s);
  }
  return v;
}

void BM_Rnea(benchmark::State& state) {
  const dyn::Multibody& m = model(static_cast<int>(state.range(0)));
  const std::vector<State> states = pool(m.coordinate_count);
  std::size_t i = 0;
  for (auto _ : state) {
    const State& s = states[i++ & 255];
    benchmark::DoNotOptimize(dyn::rnea(m, s.q, s.qd, s.qdd, s.base));
  }
  state.SetLabel(label(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_Rnea)->DenseRange(0, 2);

void BM_Split(benchmark::State& state) {
  const dyn::Multibody& m = model(static_cast<int>(state.range(0)));
  const std::vector<State> states = pool(m.coordinate_count);
  std::size_t i = 0;
  for (auto _ : state) {
    const State& s = states[i++ & 255];
    benchmark::DoNotOptimize(dyn::split(m, s.q, s.qd, s.base));
  }
  state.SetLabel(label(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_Split)->DenseRange(0, 2);

void BM_FreeAccelerations(benchmark::State& state) {
  const dyn::Multibody& m = model(static_cast<int>(state.range(0)));
  const std::vector<State> states = pool(m.coordinate_count);
  std::size_t i = 0;
  for (auto _ : state) {
    const State& s = states[i++ & 255];
    benchmark::DoNotOptimize(dyn::free_accelerations(m, s.q, s.qd, s.qdd, s.base));
  }
  state.SetLabel(label(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_FreeAccelerations)->DenseRange(1, 2);

// One RK4 step of the free Style 80 (four free-joint solves): the cost of simulating the swing
// per step of the closed loop.
void BM_Style80Rk4Step(benchmark::State& state) {
  const dyn::Multibody& m = model(1);
  const std::vector<State> states = pool(m.coordinate_count);
  std::size_t i = 0;
  for (auto _ : state) {
    const State& s = states[i++ & 255];
    dyn::Coordinates q = s.q, qd = s.qd;
    dyn::rk4_free_step(m, 0.0, 0.005, q, qd, [&](double) {
      return dyn::PrescribedMotion{s.q, s.qd, s.qdd, s.base};
    });
    benchmark::DoNotOptimize(q);
  }
  state.SetLabel("dcma, h = 5 ms");
}
BENCHMARK(BM_Style80Rk4Step);

}  // namespace
