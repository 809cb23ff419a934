// The real-time streaming generator: no allocation in sample(), consistency with the exact pose
// composition and the linear theory, derivatives, reproducibility.
#include <gtest/gtest.h>

#include <iostream>

#include "../alloc_counter.hpp"
#include "mla/sea/synthesis.hpp"
#include "test_support.hpp"

namespace mla::sea {
namespace {

TEST(StreamingMotionGenerator, SampleDoesNotAllocate) {
  const Scene s = reference_scene();
  const StreamingMotionGenerator g(s, {}, 3);
  static_assert(noexcept(g.sample(0.0)));
  double acc = 0.0;
  const mla::test::AllocationScope allocations;
  for (int i = 0; i < 1000; ++i) acc += g.sample(0.03 * i).relative.pose.z;
  EXPECT_EQ(allocations.count(), 0);
  EXPECT_TRUE(std::isfinite(acc));
}

TEST(StreamingMotionGenerator, StatisticsMatchTheLinearTheory) {
  const Scene s = reference_scene();
  StreamingOptions o;
  o.components = 600;
  const JonswapSpectrum spectrum(s.sea);
  const double wp = spectrum.omega_peak();
  // Variance of a relative DoF expected from the linear transfer function.
  double var_z = 0.0, var_roll = 0.0;
  for (double w = 0.3 * wp; w < 5.0 * wp; w += 1e-4) {
    const SceneTransfer t = scene_transfer(s, w);
    var_z += std::norm(t.relative(2)) * spectrum.density(w) * 1e-4;
    var_roll += std::norm(t.relative(3)) * spectrum.density(w) * 1e-4;
  }
  // Average over seeds of a 3 h record sampled at 0.5 s.
  double sum_eta = 0.0, sum_z = 0.0, sum_roll = 0.0;
  const int seeds = 4 * test::test_scale();
  for (int seed = 0; seed < seeds; ++seed) {
    const StreamingMotionGenerator g(s, o, 100 + seed);
    double e2 = 0.0, z1 = 0.0, z2 = 0.0, r2 = 0.0;
    const int n = 21600;
    for (int i = 0; i < n; ++i) {
      const StreamSample x = g.sample(0.5 * i);
      e2 += x.eta_m * x.eta_m;
      z1 += x.relative.pose.z;
      z2 += x.relative.pose.z * x.relative.pose.z;
      r2 += x.relative.pose.roll * x.relative.pose.roll;
    }
    sum_eta += e2 / n;
    sum_z += z2 / n - (z1 / n) * (z1 / n);
    sum_roll += r2 / n;
  }
  EXPECT_NEAR(4.0 * std::sqrt(sum_eta / seeds), 2.0, 0.1);
  EXPECT_NEAR(std::sqrt(sum_z / seeds / var_z), 1.0, 0.08);
  EXPECT_NEAR(std::sqrt(sum_roll / seeds / var_roll), 1.0, 0.08);
}

TEST(StreamingMotionGenerator, ExactPosesAndDerivatives) {
  const Scene s = reference_scene();
  const StreamingMotionGenerator g(s, {}, 9);
  for (double t : {0.0, 17.3, 3600.0, 10799.9}) {
    double eta;
    PoseState flng, lngc;
    g.vessel_motions(t, eta, flng, lngc);
    const ScenePoses p = scene_poses(s.layout, flng, lngc);
    const StreamSample x = g.sample(t);
    for (int d = 0; d < 6; ++d) {
      EXPECT_DOUBLE_EQ(x.relative.pose[d], p.relative.pose[d]);
      EXPECT_DOUBLE_EQ(x.arm_foot.pose[d], p.arm_foot.pose[d]);
    }
    // The arm foot's angles are the FLNG attitude.
    EXPECT_DOUBLE_EQ(x.arm_foot.pose.roll, flng.pose.roll);
    const double h = 1e-3;
    const StreamSample a = g.sample(t + h), b = g.sample(t - h);
    for (int d = 0; d < 6; ++d) {
      EXPECT_NEAR((a.relative.pose[d] - b.relative.pose[d]) / (2 * h), x.relative.rate[d],
                  1e-5 * (1 + std::abs(x.relative.rate[d])));
      EXPECT_NEAR((a.relative.rate[d] - b.relative.rate[d]) / (2 * h), x.relative.accel[d],
                  1e-5 * (1 + std::abs(x.relative.accel[d])));
    }
  }
}

TEST(StreamingMotionGenerator, JitteredFrequenciesAndReproducibility) {
  const Scene s = reference_scene();
  StreamingOptions o;
  o.components = 64;
  const StreamingMotionGenerator a(s, o, 1), b(s, o, 1), c(s, o, 2);
  EXPECT_EQ(a.component_count(), 64u);
  EXPECT_DOUBLE_EQ(a.sample(12.3).relative.pose.y, b.sample(12.3).relative.pose.y);
  EXPECT_NE(a.sample(12.3).relative.pose.y, c.sample(12.3).relative.pose.y);
  // Not an evenly spaced grid: spacings differ.
  const auto& w = a.omegas();
  double lo = 1e9, hi = 0;
  for (std::size_t i = 1; i < w.size(); ++i) {
    lo = std::min(lo, w[i] - w[i - 1]);
    hi = std::max(hi, w[i] - w[i - 1]);
  }
  EXPECT_GT(hi / lo, 1.5);
  o.components = 2;
  EXPECT_THROW(StreamingMotionGenerator(s, o, 1), std::invalid_argument);
}

}  // namespace
}  // namespace mla::sea
