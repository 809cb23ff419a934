// Peak picking and half-power damping on the analytic FRF of two lightly damped modes (the
// DCMA's first two modes of Table 3.1, 0.37 and 0.56 Hz, and its third at 3.69 Hz), written to
// frf.csv and read back like a measured one.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "mla/ident/frf.hpp"
#include "mla/ident/modes.hpp"

namespace {

namespace id = mla::ident;
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

struct ModeSpec {
  double f_hz, zeta, gain;
};

// Receptance of a sum of modes: sum gain w_i^2 / (w_i^2 - w^2 + 2 j zeta_i w_i w).
id::Frf analytic(const std::vector<ModeSpec>& modes, double df, double f_max) {
  id::Frf frf;
  frf.fs_hz = 2.0 * f_max;
  frf.nfft = static_cast<std::size_t>(std::llround(frf.fs_hz / df));
  for (std::size_t k = 1; static_cast<double>(k) * df <= f_max + 1e-12; ++k) {
    const double w = 2.0 * kPi * static_cast<double>(k) * df;
    cd h = 0.0;
    for (const ModeSpec& m : modes) {
      const double wn = 2.0 * kPi * m.f_hz;
      h += m.gain * wn * wn / cd(wn * wn - w * w, 2.0 * m.zeta * wn * w);
    }
    frf.frequency_hz.push_back(static_cast<double>(k) * df);
    frf.h.push_back(h);
    frf.coherence.push_back(1.0);
  }
  return frf;
}

std::vector<id::Mode> modes_of(const id::Frf& frf, const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / name;
  id::write_frf_csv(frf, path);
  const id::FrfTable t = id::read_frf_csv(path);
  std::filesystem::remove(path);
  return id::find_modes(t.frequency_hz, t.mag_db, t.coherence, {});
}

TEST(Modes, TwoLightlyDampedModesGiveBackTheirFrequenciesAndDamping) {
  const std::vector<ModeSpec> truth = {{0.56, 0.02, 1.0}, {3.69, 0.03, 0.5}};
  // df = 2 mHz: the 0.56 Hz mode's half-power band (2 zeta f = 22 mHz) holds 11 bins.
  const std::vector<id::Mode> found = modes_of(analytic(truth, 0.002, 10.0), "ident_modes.csv");
  ASSERT_EQ(found.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LT(std::abs(found[i].frequency_hz / truth[i].f_hz - 1.0), 0.01) << i;
    ASSERT_TRUE(found[i].damping_ratio.has_value());
    const double rel = std::abs(*found[i].damping_ratio / truth[i].zeta - 1.0);
    EXPECT_LT(rel, 0.05) << i << ": zeta " << *found[i].damping_ratio;
    std::printf("mode %zu: f %.5f Hz (true %.2f), zeta %.5f (true %.2f, %.2f %%), %d bins\n", i,
                found[i].frequency_hz, truth[i].f_hz, *found[i].damping_ratio, truth[i].zeta,
                100.0 * rel, found[i].bins_in_band);
  }
}

TEST(Modes, CloseModesOfTheDcmaAreSeparatedAndCoarseResolutionIsFlagged) {
  const std::vector<ModeSpec> truth = {{0.37, 0.03, 1.0}, {0.56, 0.03, 1.0}, {3.69, 0.03, 0.3}};
  const std::vector<id::Mode> fine = modes_of(analytic(truth, 0.001, 10.0), "ident_modes3.csv");
  ASSERT_EQ(fine.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(fine[i].frequency_hz / truth[i].f_hz - 1.0), 0.01) << i;
    ASSERT_TRUE(fine[i].damping_ratio.has_value());
    EXPECT_LT(std::abs(*fine[i].damping_ratio / truth[i].zeta - 1.0), 0.05) << i;
  }
  // At the thesis' 62.5 mHz the 0.37 Hz mode's band (22 mHz) falls between two bins: its
  // frequency is still found within a bin, its damping is not given.
  const std::vector<id::Mode> coarse =
      modes_of(analytic(truth, 0.0625, 10.0), "ident_modes_coarse.csv");
  ASSERT_GE(coarse.size(), 1u);
  for (const id::Mode& m : coarse) {
    if (m.frequency_hz < 1.0) {
      EXPECT_FALSE(m.damping_ratio.has_value()) << m.frequency_hz;
      EXPECT_LT(m.bins_in_band, 3);
    }
  }
}

TEST(Modes, NoiseRipplesAndLowCoherencePeaksAreNotModes) {
  std::vector<double> f, db, coh;
  for (int k = 1; k <= 400; ++k) {
    f.push_back(0.01 * k);
    db.push_back(0.5 * std::sin(0.9 * k));  // ripples of 1 dB: never 3 dB down
    coh.push_back(1.0);
  }
  EXPECT_TRUE(id::find_modes(f, db, coh, {}).empty());
  const std::vector<ModeSpec> truth = {{1.0, 0.02, 1.0}};
  id::Frf frf = analytic(truth, 0.002, 3.0);
  std::vector<double> mag;
  for (const cd h : frf.h) mag.push_back(20.0 * std::log10(std::abs(h)));
  EXPECT_EQ(id::find_modes(frf.frequency_hz, mag, frf.coherence, {}).size(), 1u);
  for (double& c : frf.coherence) c = 0.5;
  EXPECT_TRUE(id::find_modes(frf.frequency_hz, mag, frf.coherence, {}).empty());
  std::vector<double> bad = mag;
  bad[3] = std::nan("");
  EXPECT_THROW((void)id::find_modes(frf.frequency_hz, bad, frf.coherence, {}),
               std::invalid_argument);
}

}  // namespace
