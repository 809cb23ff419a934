// Step metrics against the closed-form step response of (8s^2+18s+32)/(s^3+6s^2+14s+24)
// (partial fractions; the peak, crossings and settling instants solved to 1e-12 by bisection
// on the closed form), and against MATLAB's stepinfo figures for that system.
#include <gtest/gtest.h>

#include "../expect_invalid.hpp"

#include <cmath>
#include <complex>
#include <algorithm>
#include <functional>
#include <stdexcept>
#include <vector>

#include "mla/ident/step.hpp"

namespace {

using cd = std::complex<double>;
namespace id = mla::ident;

// y(t) = sum over the poles p of Y(s) = N(s) / (s D(s)) of N(p) / (d/ds[s D(s)])(p) e^{p t}.
struct ClosedForm {
  std::vector<cd> poles, residues;
  ClosedForm() {
    const double s5 = std::sqrt(5.0);
    poles = {cd(0.0), cd(-4.0), cd(-1.0, s5), cd(-1.0, -s5)};
    for (const cd p : poles) {
      const cd num = 8.0 * p * p + 18.0 * p + 32.0;
      // s D(s) = s^4 + 6 s^3 + 14 s^2 + 24 s; derivative 4 s^3 + 18 s^2 + 28 s + 24.
      const cd den = 4.0 * p * p * p + 18.0 * p * p + 28.0 * p + 24.0;
      residues.push_back(num / den);
    }
  }
  [[nodiscard]] double y(double t) const {
    if (t < 0.0) return 0.0;
    cd r = 0.0;
    for (std::size_t i = 0; i < poles.size(); ++i) r += residues[i] * std::exp(poles[i] * t);
    return r.real();
  }
  [[nodiscard]] double dy(double t) const {
    cd r = 0.0;
    for (std::size_t i = 0; i < poles.size(); ++i)
      r += residues[i] * poles[i] * std::exp(poles[i] * t);
    return r.real();
  }
};

double bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b), fm = f(m);
    if ((fm > 0.0) == (fa > 0.0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

struct Record {
  std::vector<double> t, u, y;
};

// Sampled at dt from -0.5 s (input 0) to t_end, the step at t = 0, the output delayed by delay.
Record record(double dt, double t_end, double delay = 0.0, double gain = 1.0) {
  const ClosedForm cf;
  Record r;
  for (int k = -static_cast<int>(std::lround(0.5 / dt)); k * dt <= t_end + 1e-12; ++k) {
    const double t = k * dt;
    r.t.push_back(t);
    r.u.push_back(k >= 0 ? gain : 0.0);
    r.y.push_back(gain * cf.y(t - delay));
  }
  return r;
}

TEST(StepMetrics, MatchesTheClosedFormOfTheThirdOrderSystem) {
  const ClosedForm cf;
  const double yf = 32.0 / 24.0;
  const double t10 = bisect([&](double t) { return cf.y(t) - 0.1 * yf; }, 0.0, 0.1);
  const double t90 = bisect([&](double t) { return cf.y(t) - 0.9 * yf; }, 0.1, 0.5);
  const double tp = bisect([&](double t) { return cf.dy(t); }, 0.4, 0.8);
  const double settle2 = bisect([&](double t) { return std::abs(cf.y(t) - yf) - 0.02 * yf; },
                                3.3, 3.6);
  const double settle05 = bisect([&](double t) { return std::abs(cf.y(t) - yf) - 0.005 * yf; },
                                 4.8, 4.95);
  // The brackets hold the last exceedance (the envelope decays as e^{-t}).
  ASSERT_LT(std::abs(cf.y(3.3) - yf), 0.02 * yf * 10);
  const Record r = record(1e-3, 20.0);
  const id::StepMetrics m = id::step_metrics(r.t, r.u, r.y, {});
  EXPECT_NEAR(m.step_time_s, 0.0, 1e-12);
  EXPECT_NEAR(m.output_final, yf, 1e-6);
  EXPECT_NEAR(m.steady_state_gain, yf, 1e-6);
  EXPECT_NEAR(m.rise_time_s, t90 - t10, 1e-6);
  EXPECT_NEAR(m.settling_time_s, settle2, 1e-5);
  EXPECT_NEAR(m.peak_time_s, tp, 1e-5);
  EXPECT_NEAR(m.peak, cf.y(tp), 1e-8);
  EXPECT_NEAR(m.overshoot_pct, 100.0 * (cf.y(tp) / yf - 1.0), 1e-5);
  id::StepOptions half_pct;
  half_pct.settling_band = 0.005;
  const id::StepMetrics m05 = id::step_metrics(r.t, r.u, r.y, half_pct);
  EXPECT_NEAR(m05.settling_time_s, settle05, 1e-5);

  // MATLAB's stepinfo for this system: rise 0.2087 s and settling 3.4972 s agree to the
  // printed digits. Its peak (1.6871 at 0.5987 s, 26.5302 %) and 0.5 % settling (4.8896 s) are
  // values of its own simulation grid: the response sampled at 0.5987 s is 1.68707 (26.5303 %),
  // while the closed form peaks at 1.68725 at 0.60794 s (26.5435 %); the last 0.5 % exceedance
  // of the closed form is at 4.88977 s.
  EXPECT_NEAR(m.rise_time_s, 0.2087, 5e-5);
  EXPECT_NEAR(m.settling_time_s, 3.4972, 1e-4);
  EXPECT_NEAR(cf.y(0.5987), 1.6871, 5e-5);
  EXPECT_NEAR(100.0 * (cf.y(0.5987) / yf - 1.0), 26.5302, 2e-4);
  EXPECT_NEAR(m.peak, 1.68725, 5e-6);
  EXPECT_NEAR(m.peak_time_s, 0.60794, 1e-5);
  EXPECT_NEAR(m.overshoot_pct, 26.5435, 5e-5);
  EXPECT_NEAR(m05.settling_time_s, 4.88977, 5e-6);
  EXPECT_NEAR(m05.settling_time_s, 4.8896, 2e-4);
}

TEST(StepMetrics, CoarseSamplingStillGivesTheFiguresToAFewMilliseconds) {
  const Record r = record(0.01, 14.0);
  const id::StepMetrics m = id::step_metrics(r.t, r.u, r.y, {});
  EXPECT_NEAR(m.rise_time_s, 0.20867, 2e-3);
  EXPECT_NEAR(m.settling_time_s, 3.49725, 1e-3);
  EXPECT_NEAR(m.peak_time_s, 0.60794, 2e-3);
  EXPECT_NEAR(m.peak, 1.68725, 1e-4);
}

TEST(StepMetrics, ADelayShiftsEveryInstantAndANegativeStepMirrorsTheMetrics) {
  const Record r0 = record(1e-3, 20.0);
  const Record rd = record(1e-3, 20.0, 0.15);
  const Record rn = record(1e-3, 20.0, 0.0, -2.0);
  const id::StepMetrics m0 = id::step_metrics(r0.t, r0.u, r0.y, {});
  const id::StepMetrics md = id::step_metrics(rd.t, rd.u, rd.y, {});
  const id::StepMetrics mn = id::step_metrics(rn.t, rn.u, rn.y, {});
  EXPECT_NEAR(md.delay_s - m0.delay_s, 0.15, 1e-9);
  EXPECT_NEAR(md.rise_time_s, m0.rise_time_s, 1e-9);
  EXPECT_NEAR(md.settling_time_s - m0.settling_time_s, 0.15, 1e-7);  // y_f moves by 1e-9
  EXPECT_NEAR(md.peak_time_s - m0.peak_time_s, 0.15, 1e-9);
  // The 2 % delay of the undelayed system: y(t) = 0.02 y_f near t = 0.0035 s (slope 8).
  const ClosedForm cf;
  const double t2 = bisect([&](double t) { return cf.y(t) - 0.02 * 32.0 / 24.0; }, 0.0, 0.1);
  EXPECT_NEAR(m0.delay_s, t2, 1e-6);
  EXPECT_NEAR(mn.peak, -2.0 * m0.peak, 1e-9);
  EXPECT_NEAR(mn.overshoot_pct, m0.overshoot_pct, 1e-9);
  EXPECT_NEAR(mn.rise_time_s, m0.rise_time_s, 1e-9);
  EXPECT_NEAR(mn.steady_state_gain, m0.steady_state_gain, 1e-9);  // (-2 y)/(-2 u)
}

TEST(StepMetrics, RefusesWhatIsNotAStepResponse) {
  Record r = record(1e-2, 14.0);
  auto fails = [](const Record& rec, const std::string& text, id::StepOptions o = {}) {
    mla::test::expect_invalid_argument([&] { (void)id::step_metrics(rec.t, rec.u, rec.y, o); },
                                       text);
  };
  Record flat = r;
  for (double& u : flat.u) u = 1.0;
  fails(flat, "does not step");
  Record late = r;
  late.u[late.u.size() - 10] = 0.5;
  fails(late, "not a single step");
  Record dead = r;
  for (double& y : dead.y) y = 3.0;
  fails(dead, "does not respond");
  Record ramp = r;
  for (std::size_t i = 0; i < ramp.t.size(); ++i) ramp.y[i] = std::max(0.0, ramp.t[i]);
  fails(ramp, "has not settled");
  Record nan = r;
  nan.y[5] = std::nan("");
  fails(nan, "not finite");
  id::StepOptions bad;
  bad.settling_band = 0.7;
  fails(r, "settling band 0.7 out of range", bad);
}

}  // namespace
