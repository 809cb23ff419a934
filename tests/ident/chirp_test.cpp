// The periodic log chirp: its plan (the thesis' 62.5 mHz, 5 averages at 75 %), its
// instantaneous frequency checked on the samples (between two rising zero crossings the
// closed-form frequency integrates to one cycle), and its periodicity.
#include <gtest/gtest.h>

#include "../expect_invalid.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "mla/ident/chirp.hpp"

namespace {

namespace id = mla::ident;

TEST(Chirp, PlanOfTheThesisModalAnalysis) {
  const id::ChirpDesign d;  // 0.1-10 Hz, 62.5 mHz, 5 averages, 75 %, 256 Hz
  const id::ChirpPlan p = id::plan_chirp(d);
  EXPECT_EQ(p.nfft, 4096u);
  EXPECT_EQ(p.overlap_samples, 3072u);
  EXPECT_EQ(p.samples, 8192u);  // 4096 + 4 x 1024: two sweep periods
  EXPECT_DOUBLE_EQ(p.period_s, 16.0);
  EXPECT_DOUBLE_EQ(p.duration_s, 32.0);
  id::ChirpDesign d100 = d;
  d100.fs_hz = 100.0;
  EXPECT_EQ(id::plan_chirp(d100).nfft, 1600u);
  EXPECT_DOUBLE_EQ(id::plan_chirp(d100).duration_s, 32.0);
}

TEST(Chirp, InstantaneousFrequencyIntegratesToOneCycleBetweenRisingZeroCrossings) {
  id::ChirpDesign d;
  d.fs_hz = 2000.0;  // fine sampling: crossings interpolated to ~1e-8 cycle
  d.amplitude = 2.5;
  const std::vector<double> u = id::chirp_samples(d);
  const id::ChirpPlan p = id::plan_chirp(d);
  std::vector<double> crossings;
  for (std::size_t i = 1; i < p.nfft; ++i)  // the first period
    if (u[i - 1] < 0.0 && u[i] >= 0.0)
      crossings.push_back((static_cast<double>(i - 1) + u[i - 1] / (u[i - 1] - u[i])) / d.fs_hz);
  // sum over the period of f dt = f0 T (k - 1) / ln k = 34.4 cycles.
  ASSERT_GE(crossings.size(), 33u);
  double worst = 0.0, max_amp = 0.0;
  for (std::size_t c = 1; c < crossings.size(); ++c) {
    const double a = crossings[c - 1], b = crossings[c];
    constexpr int kSteps = 2000;  // Simpson on the closed-form frequency
    const double h = (b - a) / kSteps;
    double s = id::chirp_frequency(d, a) + id::chirp_frequency(d, b);
    for (int j = 1; j < kSteps; ++j) s += (j % 2 ? 4.0 : 2.0) * id::chirp_frequency(d, a + j * h);
    worst = std::max(worst, std::abs(s * h / 3.0 - 1.0));
  }
  for (double v : u) max_amp = std::max(max_amp, std::abs(v));
  EXPECT_LT(worst, 1e-6) << "cycles between crossings differ from 1";
  EXPECT_NEAR(max_amp, 2.5, 1e-3);
  // Log sweep: f0 at the period's start, f0 sqrt(k) at its middle, periodic.
  EXPECT_NEAR(id::chirp_frequency(d, 0.0), 0.1, 1e-12);
  EXPECT_NEAR(id::chirp_frequency(d, 8.0), 1.0, 1e-12);
  EXPECT_NEAR(id::chirp_frequency(d, 15.999999), 10.0, 1e-4);
  EXPECT_NEAR(id::chirp_frequency(d, 24.0), 1.0, 1e-12);
  for (std::size_t i = 0; i < p.nfft; ++i) ASSERT_EQ(u[i], u[i + p.nfft]);
}

TEST(Chirp, RefusesImpossibleDesigns) {
  auto fails = [](id::ChirpDesign d, const std::string& text) {
    mla::test::expect_invalid_argument([&] { (void)id::plan_chirp(d); }, text);
  };
  id::ChirpDesign d;
  d.fs_hz = 100.01;
  fails(d, "whole number of samples");
  d = {};
  d.fs_hz = 20.0;
  fails(d, "below the Nyquist frequency");
  d = {};
  d.f1_hz = 0.05;
  fails(d, "must be above f0");
  d = {};
  d.overlap = 1.0;
  fails(d, "overlap 1 out of range");
  d = {};
  d.averages = 1;
  fails(d, "averages 1");
  d = {};
  d.resolution_hz = 1e-7;
  fails(d, "samples (more than");
  d = {};
  d.amplitude = std::nan("");
  fails(d, "amplitude");
}

}  // namespace
