// Natural frequencies and damping ratios of the lightly damped modes of a structure from its
// FRF (thesis Sec. 3.1, Table 3.1), by peak picking and the half-power bandwidth:
//   a mode is a local maximum of |H| (with coherence >= min_coherence) on both sides of which
//   |H| falls below |H_peak| / sqrt(2) before rising above |H_peak| again;
//   f_n is the vertex of the parabola through the peak bin and its neighbours (in dB);
//   f_low, f_high are the half-power crossings (linear interpolation of |H| between bins);
//   zeta = (f_high - f_low) / (2 f_n)   (first order in zeta: a relative bias of O(zeta^2)).
// The damping ratio is reported only when at least `min_bins` bins lie inside the half-power
// band, which asks for a resolution df <= 2 zeta f_n / (min_bins + 1).
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mla/viz/svg_plot.hpp"

namespace mla::ident {

struct ModeOptions {
  double min_coherence = 0.8;  // peaks with a lower coherence are ignored, [0, 1]
  int min_bins = 3;            // bins inside the half-power band for a damping ratio, >= 1
  int max_modes = 20;          // the largest peaks, then sorted by frequency, >= 1
  void validate() const;
};

struct Mode {
  double frequency_hz = 0.0;
  std::optional<double> damping_ratio;  // empty when the band holds fewer than min_bins bins
  double peak_db = 0.0;
  double f_low_hz = 0.0, f_high_hz = 0.0;  // half-power frequencies
  int bins_in_band = 0;
};

// f strictly increasing (Hz), mag_db and coherence per bin. Throws std::invalid_argument for
// different lengths or fewer than 3 bins.
[[nodiscard]] std::vector<Mode> find_modes(std::span<const double> f_hz,
                                           std::span<const double> mag_db,
                                           std::span<const double> coherence,
                                           const ModeOptions& options);

// The magnitude with the modes marked.
[[nodiscard]] viz::Figure modes_figure(std::span<const double> f_hz,
                                       std::span<const double> mag_db,
                                       const std::vector<Mode>& modes, const std::string& title);

}  // namespace mla::ident
