#include "mla/ident/modes.hpp"
#include "checks.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mla::ident {
namespace {

using detail::num;

}  // namespace

void ModeOptions::validate() const {
  if (!(min_coherence >= 0.0 && min_coherence <= 1.0))
    throw std::invalid_argument("min coherence " + num(min_coherence) + " out of range [0, 1]");
  if (min_bins < 1) throw std::invalid_argument("min bins " + std::to_string(min_bins) + " < 1");
  if (max_modes < 1)
    throw std::invalid_argument("max modes " + std::to_string(max_modes) + " < 1");
}

std::vector<Mode> find_modes(std::span<const double> f, std::span<const double> db,
                             std::span<const double> coherence, const ModeOptions& options) {
  options.validate();
  const std::size_t n = f.size();
  detail::check_series(f, db, coherence, "f, magnitude and coherence must have the same length",
                       "bin", "f", "Hz");
  if (n < 3) throw std::invalid_argument("an FRF needs at least 3 bins to hold a mode");
  std::vector<double> mag(n);
  for (std::size_t i = 0; i < n; ++i) mag[i] = std::pow(10.0, db[i] / 20.0);
  std::vector<Mode> modes;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (!(mag[k] > mag[k - 1] && mag[k] >= mag[k + 1])) continue;
    if (coherence[k] < options.min_coherence) continue;
    const double half = mag[k] / std::sqrt(2.0);
    // Walk down each side to the half-power level; a higher bin first means a shoulder.
    std::size_t lo = k, hi = k;
    bool ok = true;
    while (lo > 0 && mag[lo - 1] >= half) {
      if (mag[--lo] > mag[k]) ok = false;
    }
    while (hi + 1 < n && mag[hi + 1] >= half) {
      if (mag[++hi] > mag[k]) ok = false;
    }
    if (!ok || lo == 0 || hi + 1 == n) continue;  // not a peak, or its band leaves the FRF
    Mode m;
    m.f_low_hz = f[lo - 1] + (half - mag[lo - 1]) / (mag[lo] - mag[lo - 1]) * (f[lo] - f[lo - 1]);
    m.f_high_hz = f[hi] + (mag[hi] - half) / (mag[hi] - mag[hi + 1]) * (f[hi + 1] - f[hi]);
    m.bins_in_band = static_cast<int>(hi - lo + 1);
    // The parabola through the three bins in dB (any spacing).
    const double x0 = f[k - 1] - f[k], x2 = f[k + 1] - f[k];
    const double y0 = db[k - 1] - db[k], y2 = db[k + 1] - db[k];
    const double a = (y0 / x0 - y2 / x2) / (x0 - x2);
    const double b = y0 / x0 - a * x0;
    double x = 0.0;
    if (a < 0.0) x = std::clamp(-b / (2.0 * a), x0, x2);
    m.frequency_hz = f[k] + x;
    m.peak_db = db[k] + a * x * x + b * x;
    if (m.bins_in_band >= options.min_bins)
      m.damping_ratio = (m.f_high_hz - m.f_low_hz) / (2.0 * m.frequency_hz);
    modes.push_back(m);
  }
  if (modes.size() > static_cast<std::size_t>(options.max_modes)) {
    std::sort(modes.begin(), modes.end(),
              [](const Mode& a, const Mode& b) { return a.peak_db > b.peak_db; });
    modes.resize(static_cast<std::size_t>(options.max_modes));
    std::sort(modes.begin(), modes.end(),
              [](const Mode& a, const Mode& b) { return a.frequency_hz < b.frequency_hz; });
  }
  return modes;
}

viz::Figure modes_figure(std::span<const double> f, std::span<const double> db,
                         const std::vector<Mode>& modes, const std::string& title) {
  viz::Series mag{.label = "|H|"};
  for (std::size_t i = 0; i < f.size(); ++i) {
    mag.x.push_back(std::log10(f[i]));
    mag.y.push_back(db[i]);
  }
  viz::Panel p{.title = "modes (peak picking, half-power bandwidth)",
               .x_label = "log10(f / 1 Hz)", .y_label = "|H| [dB]", .series = {mag}};
  for (const Mode& m : modes) {
    std::ostringstream label;
    label.precision(3);
    label << m.frequency_hz << " Hz";
    if (m.damping_ratio) label << ", zeta " << *m.damping_ratio;
    p.ref_lines.push_back({.vertical = true, .value = std::log10(m.frequency_hz),
                           .label = label.str(), .color = "#d62728"});
  }
  viz::Figure fig;
  fig.title = title;
  fig.panels.push_back(p);
  return fig;
}

}  // namespace mla::ident
