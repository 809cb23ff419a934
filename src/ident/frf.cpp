#include "mla/ident/frf.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mla/ident/table.hpp"
#include "mla/sea/spectral_analysis.hpp"
#include "checks.hpp"

namespace mla::ident {
namespace {

constexpr double kPi = 3.14159265358979323846;

using detail::num;

}  // namespace

void FrfOptions::validate() const {
  if (nfft < kMinNfft || nfft > kMaxNfft)
    throw std::invalid_argument("nfft " + std::to_string(nfft) + " out of range [" +
                                std::to_string(kMinNfft) + ", " + std::to_string(kMaxNfft) + "]");
  if (!(overlap >= 0.0 && overlap < 1.0))
    throw std::invalid_argument("overlap " + num(overlap) + " out of range [0, 1)");
}

std::size_t welch_segments(std::size_t samples, std::size_t nfft,
                           std::size_t overlap_samples) noexcept {
  if (nfft == 0 || overlap_samples >= nfft || samples < nfft) return 0;
  return (samples - nfft) / (nfft - overlap_samples) + 1;
}

Frf estimate_frf(std::span<const double> x, std::span<const double> y, double fs_hz,
                 const FrfOptions& options) {
  options.validate();
  if (!(fs_hz > 0.0) || !std::isfinite(fs_hz))
    throw std::invalid_argument("fs " + num(fs_hz) + " Hz must be finite and > 0");
  if (x.size() != y.size())
    throw std::invalid_argument("input and output have different lengths (" +
                                std::to_string(x.size()) + " and " + std::to_string(y.size()) +
                                ")");
  double peak = 0.0;  // the largest |sample|, to name an overflow of the spectra
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw std::invalid_argument("sample " + std::to_string(i) + " is not finite");
    peak = std::max({peak, std::abs(x[i]), std::abs(y[i])});
  }
  const auto overlap = static_cast<std::size_t>(std::floor(options.overlap *
                                                           static_cast<double>(options.nfft)));
  const std::size_t segments = welch_segments(x.size(), options.nfft, overlap);
  if (segments < 2)
    throw std::invalid_argument(
        std::to_string(x.size()) + " samples give " + std::to_string(segments) +
        " segment(s) of nfft " + std::to_string(options.nfft) + " with " +
        std::to_string(overlap) + " samples of overlap: at least 2 are needed (a longer record, "
        "a smaller --nfft or a larger --overlap)");
  const sea::CrossSpectrum s = sea::welch_cross(x, y, 1.0 / fs_hz, options.nfft, overlap);
  Frf frf;
  frf.fs_hz = fs_hz;
  frf.nfft = options.nfft;
  frf.overlap_samples = overlap;
  frf.segments = segments;
  const std::size_t bins = s.frequency_hz.size();
  frf.frequency_hz.reserve(bins - 1);
  frf.h.reserve(bins - 1);
  frf.coherence.reserve(bins - 1);
  for (std::size_t k = 1; k < bins; ++k) {
    // The bin's frequency as scipy computes it (k fs / nfft rather than k / (nfft dt)).
    const double f = static_cast<double>(k) * fs_hz / static_cast<double>(options.nfft);
    if (!std::isfinite(s.sxx[k]) || !std::isfinite(s.syy[k]) ||
        !std::isfinite(std::abs(s.sxy[k])))
      throw std::invalid_argument("the spectra overflow at " + num(f) + " Hz: samples up to " +
                                  num(peak) + " are too large; rescale the recording");
    if (!(s.sxx[k] > 0.0))
      throw std::invalid_argument("the input has no power at " + num(f) +
                                  " Hz: the FRF is undefined there");
    if (!(s.syy[k] > 0.0))
      throw std::invalid_argument("the output has no power at " + num(f) +
                                  " Hz: its magnitude would be -inf dB");
    frf.frequency_hz.push_back(f);
    frf.h.push_back(s.transfer(k));
    frf.coherence.push_back(s.coherence(k));
  }
  return frf;
}

void write_frf_csv(const Frf& frf, const std::filesystem::path& path) {
  std::vector<double> mag(frf.h.size()), phase(frf.h.size());
  for (std::size_t k = 0; k < frf.h.size(); ++k) {
    mag[k] = 20.0 * std::log10(std::abs(frf.h[k]));
    phase[k] = std::arg(frf.h[k]) * 180.0 / kPi;
  }
  write_table(path, {"f_hz", "mag_db", "phase_deg", "coherence"},
              {&frf.frequency_hz, &mag, &phase, &frf.coherence});
}

FrfTable read_frf_csv(const std::filesystem::path& path) {
  const Table t = read_table(path, "f_hz", 3);
  FrfTable frf;
  frf.source = t.source;
  frf.frequency_hz = t.column("f_hz");
  frf.mag_db = t.column("mag_db");
  frf.phase_deg = t.column("phase_deg");
  frf.coherence = t.column("coherence");
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (!(frf.frequency_hz[i] > 0.0))
      throw std::invalid_argument(t.source + ":" + std::to_string(t.lines[i]) + ": f_hz " +
                                  num(frf.frequency_hz[i]) + " must be > 0");
    if (!(frf.coherence[i] >= 0.0 && frf.coherence[i] <= 1.0 + 1e-12))
      throw std::invalid_argument(t.source + ":" + std::to_string(t.lines[i]) + ": coherence " +
                                  num(frf.coherence[i]) + " outside [0, 1]");
  }
  return frf;
}

viz::Figure bode_figure(const Frf& frf, const std::string& title) {
  viz::Series mag{.label = "|H1|"}, phase{.label = "arg H1"}, coh{.label = "coherence"};
  for (std::size_t k = 0; k < frf.h.size(); ++k) {
    const double lf = std::log10(frf.frequency_hz[k]);
    mag.x.push_back(lf);
    mag.y.push_back(20.0 * std::log10(std::abs(frf.h[k])));
    phase.x.push_back(lf);
    phase.y.push_back(std::arg(frf.h[k]) * 180.0 / kPi);
    coh.x.push_back(lf);
    coh.y.push_back(frf.coherence[k]);
  }
  const std::string x_label = "log10(f / 1 Hz)";
  viz::Figure fig;
  fig.title = title;
  fig.panels.push_back({.title = "magnitude", .x_label = x_label, .y_label = "|H1| [dB]",
                        .series = {mag}});
  fig.panels.push_back({.title = "phase (wrapped)", .x_label = x_label, .y_label = "[deg]",
                        .series = {phase}, .y_min = -180.0, .y_max = 180.0});
  fig.panels.push_back({.title = "magnitude-squared coherence", .x_label = x_label,
                        .y_label = "Cxy", .series = {coh}, .y_min = 0.0, .y_max = 1.05});
  return fig;
}

}  // namespace mla::ident
