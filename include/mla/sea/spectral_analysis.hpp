// Spectral estimates of sampled signals (Welch's method, Hann window, 50 % overlap by default), for
// checking synthesized records against the spectrum and the RAOs, and for the motion-spectra
// figures. One-sided densities in units^2/Hz.
#pragma once

#include <complex>
#include <cstddef>
#include <span>
#include <vector>

namespace mla::sea {

struct CrossSpectrum {
  std::vector<double> frequency_hz;       // k / (segment_length dt), k = 0..L/2
  std::vector<double> sxx, syy;           // one-sided PSDs (units^2/Hz)
  std::vector<std::complex<double>> sxy;  // E[conj(X) Y], one-sided
  // H1 = Sxy / Sxx: the transfer function from x to y in the Re{H e^{+i w t}} convention.
  [[nodiscard]] std::complex<double> transfer(std::size_t k) const { return sxy[k] / sxx[k]; }
  [[nodiscard]] double coherence(std::size_t k) const {
    return std::norm(sxy[k]) / (sxx[k] * syy[k]);
  }
};

// Welch PSD of x (sampling step dt_s) with segments of `segment_length` samples (>= 16,
// <= x.size()). Throws std::invalid_argument on bad sizes.
[[nodiscard]] CrossSpectrum welch_psd(std::span<const double> x, double dt_s,
                                      std::size_t segment_length);
// Welch auto and cross spectra of x (input) and y (output), same length.
[[nodiscard]] CrossSpectrum welch_cross(std::span<const double> x, std::span<const double> y,
                                        double dt_s, std::size_t segment_length);
// The same with `overlap_samples` (< segment_length) shared by consecutive segments: segments
// start at 0, L - overlap, ... while they fit (scipy.signal.csd's segments, no padding).
[[nodiscard]] CrossSpectrum welch_cross(std::span<const double> x, std::span<const double> y,
                                        double dt_s, std::size_t segment_length,
                                        std::size_t overlap_samples);

}  // namespace mla::sea
