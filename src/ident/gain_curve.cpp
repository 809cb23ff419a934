#include "mla/ident/gain_curve.hpp"
#include "checks.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mla::ident {
namespace {

constexpr double kLevelTolerance = 1e-9;  // two commands closer than this are the same level
constexpr double kMaxSamples = 1e8;

using detail::num;

void require(bool ok, const std::string& field, double v, const std::string& range) {
  if (!ok) throw std::invalid_argument(field + " " + num(v) + " out of range " + range);
}

double poly(const std::array<double, kMaxCompensationDegree + 1>& c, int degree,
            double w) noexcept {
  double r = 0.0;
  for (int k = degree; k >= 0; --k) r = r * w + c[static_cast<std::size_t>(k)];
  return r;
}

struct Fit {
  std::array<double, kMaxCompensationDegree + 1> c{};
  double rms = 0.0;
  double slope = 0.0;  // dw/du of the least-squares line
};

// u = sum c_k w^k through the branch's points (w scaled to [-1, 1] for the conditioning),
// and the line w = a + b u.
Fit fit_branch(const std::vector<GainPoint>& pts, int degree) {
  const auto m = static_cast<Eigen::Index>(pts.size());
  double scale = 0.0;
  for (const GainPoint& p : pts) scale = std::max(scale, std::abs(p.velocity));
  Eigen::MatrixXd v(m, degree + 1);
  Eigen::VectorXd rhs(m);
  Eigen::MatrixXd line(m, 2);
  Eigen::VectorXd w(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const GainPoint& p = pts[static_cast<std::size_t>(i)];
    const double x = p.velocity / scale;
    double xp = 1.0;
    for (int k = 0; k <= degree; ++k, xp *= x) v(i, k) = xp;
    rhs(i) = p.u;
    line(i, 0) = 1.0;
    line(i, 1) = p.u;
    w(i) = p.velocity;
  }
  const Eigen::VectorXd a = v.colPivHouseholderQr().solve(rhs);
  Fit f;
  double sk = 1.0;
  for (int k = 0; k <= degree; ++k, sk *= scale) f.c[static_cast<std::size_t>(k)] = a(k) / sk;
  f.rms = std::sqrt((v * a - rhs).squaredNorm() / static_cast<double>(m));
  f.slope = line.colPivHouseholderQr().solve(w)(1);
  return f;
}

}  // namespace

void SweepDesign::validate() const {
  require(range > 0.0 && range <= 1.0, "range", range, "(0, 1]");
  require(fine_range >= 0.0 && fine_range <= range, "fine range", fine_range, "[0, range]");
  require(fine_step > 0.0 && fine_step <= range, "fine step", fine_step, "(0, range]");
  require(coarse_step > 0.0 && coarse_step <= range, "coarse step", coarse_step, "(0, range]");
  require(hold_s > 0.0 && std::isfinite(hold_s), "hold", hold_s, "(0, inf) s");
  require(rest_s >= 0.0 && std::isfinite(rest_s), "rest", rest_s, "[0, inf) s");
  require(fs_hz > 0.0 && std::isfinite(fs_hz), "fs", fs_hz, "(0, inf) Hz");
}

std::vector<double> sweep_levels(const SweepDesign& d) {
  d.validate();
  std::vector<double> magnitudes;
  for (int k = 1;; ++k) {
    const double a = k * d.fine_step;
    if (a > d.fine_range + kLevelTolerance) break;
    magnitudes.push_back(a);
  }
  for (int k = 1;; ++k) {
    const double a = k * d.coarse_step;
    if (a > d.range + kLevelTolerance) break;
    if (a > d.fine_range + kLevelTolerance) magnitudes.push_back(a);
  }
  std::vector<double> levels;
  for (double a : magnitudes) {
    levels.push_back(a);
    levels.push_back(-a);
  }
  return levels;
}

SweepCommand sweep_command(const SweepDesign& d) {
  const std::vector<double> levels = sweep_levels(d);
  const double duration = static_cast<double>(levels.size()) * (d.hold_s + d.rest_s) + d.rest_s;
  const double samples = std::max(1.0, std::round(duration * d.fs_hz));  // t < duration
  if (samples > kMaxSamples)
    throw std::invalid_argument("the sweep would have " + num(samples) + " samples (more than " +
                                num(kMaxSamples) + "): a lower fs or shorter holds");
  SweepCommand c;
  const auto n = static_cast<std::size_t>(samples);
  c.t_s.resize(n);
  c.u.resize(n);
  const double period = d.hold_s + d.rest_s;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / d.fs_hz;
    c.t_s[i] = t;
    // [rest][hold level 0][rest][hold level 1]...[rest]
    const double phase = t - d.rest_s;
    double u = 0.0;
    if (phase >= 0.0) {
      const auto j = static_cast<std::size_t>(std::floor(phase / period));
      if (j < levels.size() && phase - static_cast<double>(j) * period < d.hold_s) u = levels[j];
    }
    c.u[i] = u;
  }
  return c;
}

void GainCurveOptions::validate() const {
  require(settle_fraction > 0.0 && settle_fraction <= 1.0, "settle fraction", settle_fraction,
          "(0, 1]");
  if (degree < 1 || degree > kMaxCompensationDegree)
    throw std::invalid_argument("degree " + std::to_string(degree) + " out of range [1, " +
                                std::to_string(kMaxCompensationDegree) + "]");
  if (still_threshold)
    require(*still_threshold > 0.0 && std::isfinite(*still_threshold), "still threshold",
            *still_threshold, "(0, inf)");
}

double Compensation::command(double w) const noexcept {
  double u = offset;
  if (w > 0.0)
    u = poly(positive, degree, std::min(w, w_max));
  else if (w < 0.0)
    u = poly(negative, degree, std::max(w, w_min));
  return std::clamp(u, -1.0, 1.0);  // a NaN w falls through to the offset
}

GainCurve analyze_gain_curve(std::span<const double> t, std::span<const double> u,
                             std::span<const double> y, const GainCurveOptions& options) {
  options.validate();
  const std::size_t n = t.size();
  detail::check_series(t, u, y, "t, command and output must have the same length", "sample", "t",
                       "s");
  for (std::size_t i = 0; i < n; ++i) {
    if (std::abs(u[i]) > 1.0)
      throw std::invalid_argument("command " + num(u[i]) + " at t = " + num(t[i]) +
                                  " s outside the valve's range [-1, 1]");
  }
  // The steps: runs of a constant command; each one's velocity over its settled part.
  std::vector<GainPoint> steps;
  const std::size_t min_samples = options.position ? 3 : 2;
  for (std::size_t i0 = 0; i0 < n;) {
    std::size_t i1 = i0 + 1;
    while (i1 < n && std::abs(u[i1] - u[i0]) <= kLevelTolerance) ++i1;
    const double t_end = i1 < n ? t[i1] : t[n - 1];
    const double t_settled = t_end - options.settle_fraction * (t_end - t[i0]);
    std::size_t j0 = i0;
    while (j0 < i1 && t[j0] < t_settled) ++j0;
    const std::size_t count = i1 - j0;
    if (count < min_samples)
      throw std::invalid_argument("the step to u = " + num(u[i0]) + " at t = " + num(t[i0]) +
                                  " s has " + std::to_string(count) +
                                  " settled sample(s), at least " + std::to_string(min_samples) +
                                  " needed (longer steps or a larger settle fraction)");
    double w = 0.0;
    if (options.position) {
      double mt = 0.0, my = 0.0;
      for (std::size_t j = j0; j < i1; ++j) {
        mt += t[j];
        my += y[j];
      }
      mt /= static_cast<double>(count);
      my /= static_cast<double>(count);
      double stt = 0.0, sty = 0.0;
      for (std::size_t j = j0; j < i1; ++j) {
        stt += (t[j] - mt) * (t[j] - mt);
        sty += (t[j] - mt) * (y[j] - my);
      }
      w = sty / stt;
    } else {
      for (std::size_t j = j0; j < i1; ++j) w += y[j];
      w /= static_cast<double>(count);
    }
    steps.push_back({u[i0], w, 1});
    i0 = i1;
  }
  // One point per command (the steps at the same command averaged), sorted by command.
  std::sort(steps.begin(), steps.end(),
            [](const GainPoint& a, const GainPoint& b) { return a.u < b.u; });
  GainCurve c;
  for (const GainPoint& s : steps) {
    if (!c.points.empty() && std::abs(s.u - c.points.back().u) <= kLevelTolerance) {
      GainPoint& p = c.points.back();
      p.velocity = (p.velocity * p.steps + s.velocity) / (p.steps + 1);
      ++p.steps;
    } else {
      c.points.push_back(s);
    }
  }
  if (c.points.size() < 3)
    throw std::invalid_argument("the sweep has " + std::to_string(c.points.size()) +
                                " distinct command(s): a gain curve needs more steps");
  double w_abs_max = 0.0;
  for (const GainPoint& p : c.points) w_abs_max = std::max(w_abs_max, std::abs(p.velocity));
  if (!(w_abs_max > 0.0)) throw std::invalid_argument("the joint never moves during the sweep");
  c.still_threshold = options.still_threshold.value_or(0.02 * w_abs_max);
  // Monotonic, in the direction of the overall slope, within the still threshold (the noise).
  const double dir = c.points.back().velocity >= c.points.front().velocity ? 1.0 : -1.0;
  std::size_t best = 0;
  for (std::size_t i = 1; i < c.points.size(); ++i) {
    const GainPoint& p = c.points[i];
    const GainPoint& b = c.points[best];
    if (dir * p.velocity < dir * b.velocity - c.still_threshold)
      throw std::invalid_argument(
          "non-monotonic gain curve: the steady velocity goes from " + num(b.velocity) +
          " at u = " + num(b.u) + " to " + num(p.velocity) + " at u = " + num(p.u) +
          " (tolerance " + num(c.still_threshold) + ")");
    if (dir * p.velocity > dir * b.velocity) best = i;
  }
  std::vector<GainPoint> pos, neg;
  for (const GainPoint& p : c.points) {
    if (p.velocity > c.still_threshold)
      pos.push_back(p);
    else if (p.velocity < -c.still_threshold)
      neg.push_back(p);
    else
      ++c.points_still;
  }
  const auto min_points = static_cast<std::size_t>(options.degree + 1);
  for (const auto* branch : {&pos, &neg}) {
    const char* name = branch == &pos ? "positive" : "negative";
    if (branch->size() < min_points)
      throw std::invalid_argument(
          std::string("the sweep has ") + std::to_string(branch->size()) + " step(s) with a " +
          name + " velocity beyond the still threshold " + num(c.still_threshold) + ", " +
          std::to_string(min_points) + " needed for a degree-" + std::to_string(options.degree) +
          " K^-1 (a wider sweep or a lower degree)");
  }
  c.points_positive = static_cast<int>(pos.size());
  c.points_negative = static_cast<int>(neg.size());
  const Fit fp = fit_branch(pos, options.degree), fn = fit_branch(neg, options.degree);
  c.inverse.degree = options.degree;
  c.inverse.positive = fp.c;
  c.inverse.negative = fn.c;
  c.inverse.w_max = 0.0;
  c.inverse.w_min = 0.0;
  for (const GainPoint& p : pos) c.inverse.w_max = std::max(c.inverse.w_max, p.velocity);
  for (const GainPoint& p : neg) c.inverse.w_min = std::min(c.inverse.w_min, p.velocity);
  const double edge_pos = fp.c[0], edge_neg = fn.c[0];  // K^-1 at w = 0 from each side
  c.dead_zone_low = std::min(edge_pos, edge_neg);
  c.dead_zone_high = std::max(edge_pos, edge_neg);
  // Signed: with a positive gain the positive branch is the upper edge.
  c.dead_zone_width = dir > 0.0 ? edge_pos - edge_neg : edge_neg - edge_pos;
  c.offset = 0.5 * (edge_pos + edge_neg);
  c.inverse.offset = c.offset;
  c.gain_positive = fp.slope;
  c.gain_negative = fn.slope;
  c.fit_rms_positive = fp.rms;
  c.fit_rms_negative = fn.rms;
  return c;
}

viz::Figure gain_curve_figure(const GainCurve& c, const std::string& title) {
  viz::Series pts{.label = "steady velocity per step", .color = "#1f77b4", .markers = true,
                  .line_width = 0.0};
  for (const GainPoint& p : c.points) {
    pts.x.push_back(100.0 * p.u);
    pts.y.push_back(p.velocity);
  }
  viz::Series inv{.label = "K^-1 fit (eq. 3.3)", .color = "#d62728"};
  constexpr int kSamples = 100;
  for (int i = 0; i <= kSamples; ++i) {
    const double w = c.inverse.w_min * (1.0 - static_cast<double>(i) / kSamples);
    inv.x.push_back(100.0 * c.inverse.command(w == 0.0 ? -1e-300 : w));
    inv.y.push_back(w);
  }
  inv.x.push_back(std::nan(""));  // break the line across the dead zone
  inv.y.push_back(std::nan(""));
  for (int i = 0; i <= kSamples; ++i) {
    const double w = c.inverse.w_max * static_cast<double>(i) / kSamples;
    inv.x.push_back(100.0 * c.inverse.command(w == 0.0 ? 1e-300 : w));
    inv.y.push_back(w);
  }
  viz::Figure fig;
  fig.title = title;
  viz::Panel p{.title = "steady-state gain curve", .x_label = "valve command u [%]",
               .y_label = "steady velocity", .series = {pts, inv}};
  p.ref_lines.push_back({.vertical = true, .value = 100.0 * c.dead_zone_low,
                         .label = "dead zone"});
  p.ref_lines.push_back({.vertical = true, .value = 100.0 * c.dead_zone_high, .label = ""});
  p.ref_lines.push_back({.vertical = true, .value = 100.0 * c.offset, .label = "offset",
                         .color = "#2ca02c"});
  fig.panels.push_back(p);
  return fig;
}

}  // namespace mla::ident
