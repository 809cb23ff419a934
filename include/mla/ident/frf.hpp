// Frequency response of a recorded input/output pair by the H1 estimator (thesis Sec. 3.1,
// eq. 3.2, with the spectra averaged as a vibrometer does): H1(f) = Sxy(f) / Sxx(f), where Sxx
// and Sxy are Welch averages over segments of nfft samples (Hann window, the segment's mean
// removed, consecutive segments sharing floor(overlap * nfft) samples), and the
// magnitude-squared coherence Cxy = |Sxy|^2 / (Sxx Syy). The segments and scalings are those of
// scipy.signal.csd / welch / coherence with window='hann', detrend='constant'.
#pragma once

#include <complex>
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "mla/viz/svg_plot.hpp"

namespace mla::ident {

inline constexpr std::size_t kMinNfft = 16;
inline constexpr std::size_t kMaxNfft = std::size_t{1} << 24;

struct FrfOptions {
  std::size_t nfft = 1024;  // segment length, samples (any size in [16, 2^24]; FFTW is fastest
                            // for sizes with small prime factors)
  double overlap = 0.5;     // fraction of a segment shared by consecutive segments, [0, 1)
  void validate() const;    // throws std::invalid_argument naming the field and the value
};

// One-sided, from the first bin above DC (k = 1 .. nfft/2: the mean is removed, so DC carries
// no information) to the Nyquist frequency.
struct Frf {
  std::vector<double> frequency_hz;        // k fs / nfft
  std::vector<std::complex<double>> h;     // H1 = Sxy / Sxx, output units per input unit
  std::vector<double> coherence;           // Cxy in [0, 1]
  double fs_hz = 0.0;
  std::size_t nfft = 0;
  std::size_t overlap_samples = 0;
  std::size_t segments = 0;                // number of averaged segments (>= 2)

  [[nodiscard]] double resolution_hz() const noexcept {
    return fs_hz / static_cast<double>(nfft);
  }
};

// The H1 FRF from input x to output y sampled at fs_hz. Throws std::invalid_argument for bad
// options, different lengths, fewer than 2 segments (the coherence of one segment is 1
// whatever the data), non-finite samples, or a bin where the input or the output has no power
// (H1 or the coherence would be undefined), naming the frequency.
[[nodiscard]] Frf estimate_frf(std::span<const double> x, std::span<const double> y,
                               double fs_hz, const FrfOptions& options);

// Number of Welch segments of `samples` samples (0 when nfft > samples).
[[nodiscard]] std::size_t welch_segments(std::size_t samples, std::size_t nfft,
                                         std::size_t overlap_samples) noexcept;

// frf.csv: f_hz, mag_db (20 log10 |H|), phase_deg (arg H in (-180, 180], not unwrapped),
// coherence, at 17 significant digits.
void write_frf_csv(const Frf& frf, const std::filesystem::path& path);

// An FRF read back from frf.csv (f_hz strictly increasing; coherence in [0, 1]).
struct FrfTable {
  std::string source;
  std::vector<double> frequency_hz, mag_db, phase_deg, coherence;
};
[[nodiscard]] FrfTable read_frf_csv(const std::filesystem::path& path);

// The Bode figure: magnitude (dB), phase (deg) and coherence against log10 of the frequency.
[[nodiscard]] viz::Figure bode_figure(const Frf& frf, const std::string& title);

}  // namespace mla::ident
