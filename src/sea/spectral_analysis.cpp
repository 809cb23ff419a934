#include "mla/sea/spectral_analysis.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fft_support.hpp"
#include "mla/sea/spectrum.hpp"

namespace mla::sea {
namespace {

using cd = std::complex<double>;

CrossSpectrum welch(std::span<const double> x, const std::span<const double>* y, double dt,
                    std::size_t seg, std::size_t overlap) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("welch: dt_s must be > 0");
  if (seg < 16 || seg > x.size())
    throw std::invalid_argument("welch: segment_length " + std::to_string(seg) +
                                " must be in [16, " + std::to_string(x.size()) + "]");
  if (y && y->size() != x.size())
    throw std::invalid_argument("welch: x and y must have the same length");
  if (overlap >= seg)
    throw std::invalid_argument("welch: overlap " + std::to_string(overlap) +
                                " samples must be below the segment length " + std::to_string(seg));
  const std::size_t bins = seg / 2 + 1, step = seg - overlap;
  std::vector<double> window(seg);
  double wsum2 = 0.0;
  for (std::size_t i = 0; i < seg; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(seg));
    wsum2 += window[i] * window[i];
  }
  double* in = static_cast<double*>(fftw_malloc(sizeof(double) * seg));
  cd* out = static_cast<cd*>(fftw_malloc(sizeof(cd) * bins));
  cd* out2 = static_cast<cd*>(fftw_malloc(sizeof(cd) * bins));
  fftw_plan plan;
  {
    std::lock_guard<std::mutex> lock(detail::fftw_planner_mutex());
    plan = fftw_plan_dft_r2c_1d(static_cast<int>(seg), in, reinterpret_cast<fftw_complex*>(out),
                                FFTW_ESTIMATE);
  }
  CrossSpectrum s;
  s.frequency_hz.resize(bins);
  s.sxx.assign(bins, 0.0);
  s.syy.assign(bins, 0.0);
  s.sxy.assign(bins, cd(0.0));
  std::size_t count = 0;
  for (std::size_t start = 0; start + seg <= x.size(); start += step, ++count) {
    double mean = 0.0;
    for (std::size_t i = 0; i < seg; ++i) mean += x[start + i];
    mean /= static_cast<double>(seg);
    for (std::size_t i = 0; i < seg; ++i) in[i] = (x[start + i] - mean) * window[i];
    fftw_execute_dft_r2c(plan, in, reinterpret_cast<fftw_complex*>(out));
    if (y) {
      double my = 0.0;
      for (std::size_t i = 0; i < seg; ++i) my += (*y)[start + i];
      my /= static_cast<double>(seg);
      for (std::size_t i = 0; i < seg; ++i) in[i] = ((*y)[start + i] - my) * window[i];
      fftw_execute_dft_r2c(plan, in, reinterpret_cast<fftw_complex*>(out2));
    }
    for (std::size_t k = 0; k < bins; ++k) {
      s.sxx[k] += std::norm(out[k]);
      if (y) {
        s.syy[k] += std::norm(out2[k]);
        s.sxy[k] += std::conj(out[k]) * out2[k];
      }
    }
  }
  // One-sided density: 2 |X|^2 dt / sum(w^2) (not doubled at DC and Nyquist).
  const double norm = dt / (wsum2 * static_cast<double>(count));
  for (std::size_t k = 0; k < bins; ++k) {
    const double f = (k == 0 || (seg % 2 == 0 && k == bins - 1)) ? 1.0 : 2.0;
    s.frequency_hz[k] = static_cast<double>(k) / (static_cast<double>(seg) * dt);
    s.sxx[k] *= f * norm;
    s.syy[k] *= f * norm;
    s.sxy[k] *= f * norm;
  }
  if (!y) {
    s.syy = s.sxx;
    s.sxy.assign(bins, cd(0.0));
  }
  {
    std::lock_guard<std::mutex> lock(detail::fftw_planner_mutex());
    fftw_destroy_plan(plan);
  }
  fftw_free(in);
  fftw_free(out);
  fftw_free(out2);
  return s;
}

}  // namespace

CrossSpectrum welch_psd(std::span<const double> x, double dt_s, std::size_t segment_length) {
  return welch(x, nullptr, dt_s, segment_length, segment_length / 2);
}

CrossSpectrum welch_cross(std::span<const double> x, std::span<const double> y, double dt_s,
                          std::size_t segment_length) {
  return welch(x, &y, dt_s, segment_length, segment_length / 2);
}

CrossSpectrum welch_cross(std::span<const double> x, std::span<const double> y, double dt_s,
                          std::size_t segment_length, std::size_t overlap_samples) {
  return welch(x, &y, dt_s, segment_length, overlap_samples);
}

}  // namespace mla::sea
