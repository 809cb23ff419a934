// The H1 FRF of a known linear system driven by the chirp excitation: a second-order system
// (f_n = 2 Hz, zeta = 0.1) simulated exactly (zero-order-hold discretization, whose FRF is
// C (e^{jw dt} I - A_d)^{-1} B_d in closed form), estimated with the chirp's plan. Exactness
// against scipy.signal is checked by frf_scipy_test.py.
#include <gtest/gtest.h>

#include "../expect_invalid.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include "mla/core/random.hpp"
#include "mla/ident/chirp.hpp"
#include "mla/ident/frf.hpp"

namespace {

namespace id = mla::ident;
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// exp(M) by scaling and squaring of a Taylor series (M small after scaling).
Eigen::Matrix3d expm(const Eigen::Matrix3d& m) {
  int s = 0;
  double norm = m.lpNorm<Eigen::Infinity>();
  while (norm > 0.1) {
    norm /= 2.0;
    ++s;
  }
  const Eigen::Matrix3d a = m / std::pow(2.0, s);
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity(), term = Eigen::Matrix3d::Identity();
  for (int k = 1; k < 25; ++k) {
    term = term * a / k;
    r += term;
  }
  for (int i = 0; i < s; ++i) r = r * r;
  return r;
}

struct SecondOrder {
  double fn_hz, zeta, dt;
  Eigen::Matrix2d ad;
  Eigen::Vector2d bd;
  SecondOrder(double f, double z, double step) : fn_hz(f), zeta(z), dt(step) {
    const double wn = 2.0 * kPi * f;
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    m << 0.0, 1.0, 0.0, -wn * wn, -2.0 * z * wn, wn * wn, 0.0, 0.0, 0.0;
    const Eigen::Matrix3d e = expm(m * dt);
    ad = e.topLeftCorner<2, 2>();
    bd = e.topRightCorner<2, 1>();
  }
  [[nodiscard]] std::vector<double> simulate(const std::vector<double>& u) const {
    std::vector<double> y(u.size());
    Eigen::Vector2d x = Eigen::Vector2d::Zero();
    for (std::size_t k = 0; k < u.size(); ++k) {
      y[k] = x(0);
      x = ad * x + bd * u[k];
    }
    return y;
  }
  [[nodiscard]] cd response(double f_hz) const {
    const cd z = std::exp(cd(0.0, 2.0 * kPi * f_hz * dt));
    const Eigen::Matrix2cd m = z * Eigen::Matrix2cd::Identity() - ad.cast<cd>();
    return (m.inverse() * bd.cast<cd>())(0);
  }
};

TEST(Frf, ChirpDrivenSecondOrderSystemMatchesItsClosedFormWhereCoherent) {
  id::ChirpDesign d;  // the thesis' plan: 62.5 mHz, 5 averages, 75 %; fs 256 Hz
  const id::ChirpPlan plan = id::plan_chirp(d);
  const std::vector<double> u = id::chirp_samples(d);
  const SecondOrder sys(2.0, 0.1, 1.0 / d.fs_hz);
  std::vector<double> y = sys.simulate(u);
  mla::core::Random rng(7);
  for (double& v : y) v += 1e-3 * rng.normal();  // sensor noise, 60 dB below the response
  const id::Frf frf = id::estimate_frf(u, y, d.fs_hz, {.nfft = plan.nfft, .overlap = d.overlap});
  EXPECT_EQ(frf.segments, 5u);
  EXPECT_DOUBLE_EQ(frf.resolution_hz(), 0.0625);
  double worst_mag = 0.0, worst_phase_deg = 0.0;
  int checked = 0;
  for (std::size_t k = 0; k < frf.h.size(); ++k) {
    const double f = frf.frequency_hz[k];
    if (f < 0.2 || f > 10.0 || frf.coherence[k] < 0.99) continue;
    const cd h = sys.response(f);
    worst_mag = std::max(worst_mag, std::abs(std::abs(frf.h[k]) / std::abs(h) - 1.0));
    worst_phase_deg = std::max(worst_phase_deg, std::abs(std::arg(frf.h[k] / h)) * 180.0 / kPi);
    ++checked;
    if (std::getenv("MLA_IDENT_VERBOSE"))
      std::printf("%.4f %.5f %.4f %.5f\n", f, std::abs(frf.h[k]) / std::abs(h) - 1.0,
                  std::arg(frf.h[k] / h) * 180.0 / kPi, frf.coherence[k]);
  }
  // Coherent over nearly all of the band (157 bins from 0.25 to 10 Hz). The largest errors
  // (1.9 %, 1.7 deg) are at the resonance, whose half-power band (0.4 Hz) spans 6 bins: the
  // Hann window's leakage and the start-up transient; and at the band's end (2.5 % at 9.9 Hz,
  // 32 dB above the noise).
  EXPECT_GE(checked, 140);
  EXPECT_LT(worst_mag, 0.03);
  EXPECT_LT(worst_phase_deg, 2.5);
  std::printf("chirp FRF of the 2 Hz / zeta 0.1 system: %d coherent bins, worst |H| error %.4f, "
              "worst phase error %.3f deg\n", checked, worst_mag, worst_phase_deg);
}

TEST(Frf, WhiteNoiseThroughADelayLineGivesUnitGainAndLinearPhase) {
  mla::core::Random rng(3);
  const std::size_t n = 16384, delay = 3;
  std::vector<double> x(n), y(n, 0.0);
  for (double& v : x) v = rng.normal();
  for (std::size_t i = delay; i < n; ++i) y[i] = 0.5 * x[i - delay];
  const double fs = 100.0;
  const id::Frf frf = id::estimate_frf(x, y, fs, {.nfft = 512, .overlap = 0.5});
  EXPECT_EQ(frf.segments, 63u);
  EXPECT_EQ(frf.h.size(), 256u);  // bins 1 .. 256
  for (std::size_t k = 0; k < frf.h.size(); ++k) {
    const double f = frf.frequency_hz[k];
    const cd expected = 0.5 * std::exp(cd(0.0, -2.0 * kPi * f * delay / fs));
    // Leakage of the 3-sample shift in 512-sample segments: < 1 % in gain.
    ASSERT_NEAR(std::abs(frf.h[k] / expected), 1.0, 0.02) << f;
    ASSERT_NEAR(std::arg(frf.h[k] / expected), 0.0, 0.02) << f;
    ASSERT_GT(frf.coherence[k], 0.95) << f;
  }
}

TEST(Frf, RefusesBadOptionsAndDegenerateSignals) {
  auto fails = [](auto&& call, const std::string& text) {
    mla::test::expect_invalid_argument(call, text);
  };
  std::vector<double> x(1000), y(1000);
  mla::core::Random rng(1);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = rng.normal();
    y[i] = rng.normal();
  }
  fails([&] { (void)id::estimate_frf(x, y, 10.0, {.nfft = 8}); }, "nfft 8 out of range");
  fails([&] { (void)id::estimate_frf(x, y, 10.0, {.nfft = 64, .overlap = 1.0}); },
        "overlap 1 out of range");
  fails([&] { (void)id::estimate_frf(x, y, 0.0, {.nfft = 64}); }, "fs 0 Hz");
  fails([&] { (void)id::estimate_frf(x, y, 10.0, {.nfft = 600, .overlap = 0.0}); },
        "1 segment(s)");
  std::vector<double> flat(1000, 2.0);
  fails([&] { (void)id::estimate_frf(flat, y, 10.0, {.nfft = 64}); }, "the input has no power");
  fails([&] { (void)id::estimate_frf(x, flat, 10.0, {.nfft = 64}); }, "the output has no power");
  std::vector<double> bad = x;
  bad[17] = std::nan("");
  fails([&] { (void)id::estimate_frf(bad, y, 10.0, {.nfft = 64}); }, "sample 17 is not finite");
  // Finite samples whose spectra overflow are named as such, not as an input without power.
  std::vector<double> huge = x;
  for (double& v : huge) v *= 1e300;
  fails([&] { (void)id::estimate_frf(huge, y, 10.0, {.nfft = 64}); }, "the spectra overflow");
  EXPECT_EQ(id::welch_segments(1000, 64, 32), 30u);
  EXPECT_EQ(id::welch_segments(63, 64, 32), 0u);
}

}  // namespace
