#include "mla/ident/chirp.hpp"
#include "checks.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mla::ident {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxSamples = 1e8;

using detail::num;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

// The whole number nearest to x when x is one (within 1e-9 relative), else -1.
double whole(double x) {
  const double r = std::round(x);
  return std::abs(x - r) <= 1e-9 * std::max(1.0, std::abs(x)) ? r : -1.0;
}

double period(const ChirpDesign& d) noexcept { return 1.0 / d.resolution_hz; }

}  // namespace

void ChirpDesign::validate() const {
  require(fs_hz > 0.0 && std::isfinite(fs_hz), "fs " + num(fs_hz) + " Hz must be > 0");
  require(f0_hz > 0.0 && std::isfinite(f0_hz), "f0 " + num(f0_hz) + " Hz must be > 0");
  require(f1_hz > f0_hz && std::isfinite(f1_hz),
          "f1 " + num(f1_hz) + " Hz must be above f0 " + num(f0_hz) + " Hz");
  require(f1_hz < 0.5 * fs_hz, "f1 " + num(f1_hz) + " Hz must be below the Nyquist frequency " +
                                   num(0.5 * fs_hz) + " Hz (fs " + num(fs_hz) + " Hz)");
  require(resolution_hz > 0.0 && resolution_hz <= f0_hz,
          "resolution " + num(resolution_hz) + " Hz must be in (0, f0 = " + num(f0_hz) + " Hz]");
  require(averages >= 2, "averages " + std::to_string(averages) + " must be >= 2");
  require(overlap >= 0.0 && overlap < 1.0, "overlap " + num(overlap) + " out of range [0, 1)");
  require(amplitude > 0.0 && std::isfinite(amplitude),
          "amplitude " + num(amplitude) + " must be > 0");
  const double nfft = whole(fs_hz / resolution_hz);
  require(nfft >= 16.0, "fs / resolution = " + num(fs_hz / resolution_hz) +
                            " must be a whole number of samples >= 16");
  require(whole(overlap * nfft) >= 0.0,
          "overlap x nfft = " + num(overlap * nfft) + " must be a whole number of samples");
  const double samples = nfft + (averages - 1) * (nfft - std::round(overlap * nfft));
  require(samples <= kMaxSamples, "the chirp would have " + num(samples) +
                                      " samples (more than " + num(kMaxSamples) + ")");
}

ChirpPlan plan_chirp(const ChirpDesign& d) {
  d.validate();
  ChirpPlan p;
  p.nfft = static_cast<std::size_t>(std::round(d.fs_hz / d.resolution_hz));
  p.overlap_samples = static_cast<std::size_t>(std::round(d.overlap * static_cast<double>(p.nfft)));
  p.samples = p.nfft + static_cast<std::size_t>(d.averages - 1) * (p.nfft - p.overlap_samples);
  p.period_s = period(d);
  p.duration_s = static_cast<double>(p.samples) / d.fs_hz;
  return p;
}

double chirp_frequency(const ChirpDesign& d, double t_s) noexcept {
  const double T = period(d);
  const double tau = t_s - T * std::floor(t_s / T);
  return d.f0_hz * std::pow(d.f1_hz / d.f0_hz, tau / T);
}

double chirp_value(const ChirpDesign& d, double t_s) noexcept {
  const double T = period(d);
  const double tau = t_s - T * std::floor(t_s / T);
  const double k = d.f1_hz / d.f0_hz;
  const double phi = 2.0 * kPi * d.f0_hz * T * (std::pow(k, tau / T) - 1.0) / std::log(k);
  return d.amplitude * std::sin(phi);
}

std::vector<double> chirp_samples(const ChirpDesign& d) {
  const ChirpPlan p = plan_chirp(d);
  std::vector<double> u(p.samples);
  // The phase restarts every nfft samples exactly (the index, not t mod T, which rounds).
  for (std::size_t i = 0; i < p.samples; ++i)
    u[i] = chirp_value(d, static_cast<double>(i % p.nfft) / d.fs_hz);
  return u;
}

}  // namespace mla::ident
