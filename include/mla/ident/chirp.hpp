// The excitation of a modal analysis or of an FRF measurement: a periodic logarithmic chirp
// (thesis Sec. 3.1: [0.1 Hz, 10 Hz], 62.5 mHz resolution, 5 averages with 75 % overlap). The
// sweep's period is one FFT segment, T = 1 / resolution, so that every Welch segment, wherever
// it starts, holds one whole period and excites every frequency of the band:
//   nfft     = fs / resolution                                   (16 s, 4096 samples at 256 Hz)
//   samples  = nfft + (averages - 1) (nfft - overlap nfft)       (2 nfft for 5 averages at 75 %)
//   u(t)     = A sin(phi(t mod T)),  phi(tau) = 2 pi f0 T (k^(tau/T) - 1) / ln k,  k = f1 / f0
//   f(tau)   = phi'(tau) / (2 pi) = f0 k^(tau / T)               (instantaneous frequency)
#pragma once

#include <cstddef>
#include <vector>

namespace mla::ident {

struct ChirpDesign {
  double f0_hz = 0.1;           // start frequency, > 0
  double f1_hz = 10.0;          // end frequency, > f0 and < fs / 2
  double resolution_hz = 0.0625;
  int averages = 5;             // Welch segments, >= 2
  double overlap = 0.75;        // [0, 1)
  double fs_hz = 256.0;
  double amplitude = 1.0;       // in the command's unit, > 0
  // Throws std::invalid_argument naming the field and the value (also when fs / resolution or
  // overlap nfft is not a whole number of samples).
  void validate() const;
};

struct ChirpPlan {
  std::size_t nfft = 0;             // samples per segment (= per sweep period)
  std::size_t overlap_samples = 0;  // overlap nfft
  std::size_t samples = 0;          // of the whole excitation
  double period_s = 0.0;            // T
  double duration_s = 0.0;          // samples / fs
};
[[nodiscard]] ChirpPlan plan_chirp(const ChirpDesign& design);

// Instantaneous frequency (Hz) and value of the chirp at t (s, >= 0).
[[nodiscard]] double chirp_frequency(const ChirpDesign& design, double t_s) noexcept;
[[nodiscard]] double chirp_value(const ChirpDesign& design, double t_s) noexcept;

// The samples u_i = chirp_value(i / fs), i < plan.samples.
[[nodiscard]] std::vector<double> chirp_samples(const ChirpDesign& design);

}  // namespace mla::ident
