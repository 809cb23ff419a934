// Side-by-side comparison of mla::otg with Ruckig (optional: built only when CMake is given
// -DMLA_RUCKIG_SOURCE=<a Ruckig source tree>; never a dependency, never in CI):
//   build/bench/otg_ruckig_compare
// Both libraries solve the same pools (otg_pools.hpp: every axis class and kind of start; 1, 3
// and 7 synchronized axes, a_max = d_max as Ruckig has one acceleration bound), interleaved in
// one process: for each problem, a block of 16 calls of one, then of the other, timed with the
// steady clock; the medians over problems are printed with their ratio, and the durations are
// compared (the largest relative difference; both are time-optimal, so they must agree).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <ruckig/ruckig.hpp>

#include "mla/otg/generator.hpp"
#include "otg_pools.hpp"

namespace {

using namespace mla::otg;
using namespace mla::otg::bench;

constexpr int kRepeats = 16;

template <class F>
double block_ns(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < kRepeats; ++r) f();
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / kRepeats;
}

double median(std::vector<double> x) {
  std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
  return x[x.size() / 2];
}

template <std::size_t N>
void compare(const char* name, AxisClass c, Start s, std::size_t problems, std::uint64_t seed) {
  mla::core::Random rng(seed);
  std::vector<std::array<Problem, N>> pool(problems);
  for (auto& axes : pool) {
    for (auto& p : axes) p = draw(rng, c, s);
  }
  ruckig::Ruckig<N> otg;
  ruckig::InputParameter<N> input;
  ruckig::Trajectory<N> ruckig_trajectory;
  std::array<Trajectory, N> ours;
  std::vector<double> ours_ns, ruckig_ns;
  double worst = 0.0;
  int failures = 0;
  for (const auto& axes : pool) {
    std::array<State, N> starts;
    std::array<double, N> targets;
    std::array<Limits, N> limits;
    for (std::size_t k = 0; k < N; ++k) {
      starts[k] = axes[k].start;
      targets[k] = axes[k].target;
      limits[k] = axes[k].limits;
      input.current_position[k] = axes[k].start.p;
      input.current_velocity[k] = axes[k].start.v;
      input.current_acceleration[k] = axes[k].start.a;
      input.target_position[k] = axes[k].target;
      input.target_velocity[k] = 0.0;
      input.target_acceleration[k] = 0.0;
      input.max_velocity[k] = axes[k].limits.v_max;
      input.max_acceleration[k] = axes[k].limits.a_max;
      input.max_jerk[k] = axes[k].limits.j_max;
    }
    double duration = 0.0;
    Status status;
    ruckig::Result result = ruckig::Result::Working;
    const auto solve_ours = [&] {
      if constexpr (N == 1) {
        status = generate_time_optimal(starts[0], targets[0], limits[0], ours[0]);
        duration = ours[0].duration();
      } else {
        status = generate_synchronized(starts, targets, limits, ours, duration);
      }
    };
    const auto solve_ruckig = [&] { result = otg.calculate(input, ruckig_trajectory); };
    ours_ns.push_back(block_ns(solve_ours));
    ruckig_ns.push_back(block_ns(solve_ruckig));
    if (!status.ok() || result != ruckig::Result::Working) {
      ++failures;
      continue;
    }
    const double theirs = ruckig_trajectory.get_duration();
    worst = std::max(worst, std::fabs(duration - theirs) / std::max(1.0, theirs));
  }
  const double a = median(ours_ns), b = median(ruckig_ns);
  std::printf("| %-44s | %8.0f | %8.0f | %5.2fx | %.1e | %d |\n", name, a, b, b / a, worst,
              failures);
}

}  // namespace

int main() {
  std::printf("| problems (median over %d problems of a block of %d calls) | mla::otg ns | Ruckig "
              "ns | ratio | max rel. duration diff | failures |\n|---|---|---|---|---|---|\n",
              1024, kRepeats);
  const char* classes[] = {"generic SI", "scaled arm (deg)", "full-scale arm (deg)", "fast robot",
                           "any class"};
  const char* starts[] = {"rest to rest", "moving start", "moving start with acceleration"};
  char name[128];
  for (int c = 0; c < 5; ++c) {
    for (int s = 0; s < 3; ++s) {
      std::snprintf(name, sizeof name, "1 axis, %s, %s", classes[c], starts[s]);
      compare<1>(name, static_cast<AxisClass>(c), static_cast<Start>(s), 1024,
                 3000 + 10 * c + s);
    }
  }
  for (int s = 0; s < 3; ++s) {
    std::snprintf(name, sizeof name, "3 synchronized axes, any class, %s", starts[s]);
    compare<3>(name, AxisClass::Any, static_cast<Start>(s), 256, 3100 + s);
  }
  for (int s = 0; s < 3; ++s) {
    std::snprintf(name, sizeof name, "7 synchronized axes, any class, %s", starts[s]);
    compare<7>(name, AxisClass::Any, static_cast<Start>(s), 256, 3200 + s);
  }
  return 0;
}
