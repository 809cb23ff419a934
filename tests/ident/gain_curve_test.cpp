// The gain curve of a synthetic joint with a known dead zone, offset and gains (the static
// curve behind a transport delay and a first-order lag, with sensor noise), driven by the
// generated sweep: the tool must give them back, from velocity and from encoder positions,
// and K(K^-1(w)) = w; a non-monotonic curve is an error.
#include <gtest/gtest.h>

#include "../expect_invalid.hpp"

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "../alloc_counter.hpp"
#include "mla/core/random.hpp"
#include "mla/ident/gain_curve.hpp"

namespace {

namespace id = mla::ident;

// The static curve: w = k+ (u - high) above the dead zone, k- (u - low) below, 0 inside.
struct Curve {
  double low = -0.012, high = 0.02, k_pos = 2.0, k_neg = 1.6;  // rad/s per unit command
  [[nodiscard]] double operator()(double u) const {
    if (u > high) return k_pos * (u - high);
    if (u < low) return k_neg * (u - low);
    return 0.0;
  }
};

struct Recording {
  std::vector<double> t, u, w, q;
};

// The sweep through delay 0.1 s and lag 0.15 s (exact for a piecewise-constant input), the
// velocity with noise of sigma 2 mrad/s, the position integrated and quantized at 1e-5 rad.
Recording run(const std::function<double(double)>& k, const id::SweepDesign& d) {
  const id::SweepCommand c = id::sweep_command(d);
  Recording r;
  r.t = c.t_s;
  r.u = c.u;
  const double dt = 1.0 / d.fs_hz, a = std::exp(-dt / 0.15);
  const auto delay = static_cast<std::size_t>(std::lround(0.1 / dt));
  mla::core::Random rng(11);
  double w = 0.0, q = 0.0;
  for (std::size_t i = 0; i < c.u.size(); ++i) {
    const double target = k(i >= delay ? c.u[i - delay] : 0.0);
    r.w.push_back(w + 2e-3 * rng.normal());
    r.q.push_back(1e-5 * std::round(q / 1e-5));
    q += dt * target + (w - target) * 0.15 * (1.0 - a);  // exact integral of the lag's output
    w = target + (w - target) * a;
  }
  return r;
}

TEST(GainCurve, SweepLevelsFollowTheThesis) {
  const id::SweepDesign d;
  const std::vector<double> levels = id::sweep_levels(d);
  // 0.1 % steps up to 3 % (30 magnitudes), 1 % steps from 4 % to 15 % (12), each +-.
  ASSERT_EQ(levels.size(), 84u);
  EXPECT_DOUBLE_EQ(levels[0], 0.001);
  EXPECT_DOUBLE_EQ(levels[1], -0.001);
  EXPECT_NEAR(levels[59], -0.03, 1e-12);
  EXPECT_NEAR(levels[60], 0.04, 1e-12);
  EXPECT_NEAR(levels[83], -0.15, 1e-12);
  const id::SweepCommand c = id::sweep_command(d);
  EXPECT_NEAR(c.t_s.back(), 84 * 4.0 - 0.01, 1e-9);  // the last sample of the last level
  EXPECT_DOUBLE_EQ(c.u.back(), -0.15);
}

TEST(GainCurve, RecoversDeadZoneOffsetAndGainsFromVelocityAndFromPosition) {
  const Curve k;
  const id::SweepDesign d;
  const Recording r = run(k, d);
  for (const bool position : {false, true}) {
    id::GainCurveOptions o;
    o.position = position;
    const id::GainCurve c = id::analyze_gain_curve(r.t, r.u, position ? r.q : r.w, o);
    SCOPED_TRACE(position ? "position" : "velocity");
    EXPECT_EQ(c.points.size(), 84u);
    // Within a fifth of the 0.1 % step.
    EXPECT_NEAR(c.dead_zone_low, k.low, 2e-4);
    EXPECT_NEAR(c.dead_zone_high, k.high, 2e-4);
    EXPECT_NEAR(c.offset, 0.5 * (k.low + k.high), 2e-4);
    EXPECT_NEAR(c.dead_zone_width, k.high - k.low, 3e-4);
    EXPECT_NEAR(c.gain_positive / k.k_pos, 1.0, 0.01);
    EXPECT_NEAR(c.gain_negative / k.k_neg, 1.0, 0.01);
    // K^-1 inverts the curve: K(K^-1(w)) = w over the swept range, 1 % of the largest w.
    const double w_big = k(0.15);
    for (double w = -0.2; w <= 0.25; w += 0.01) {
      if (std::abs(w) < 1e-9) continue;
      EXPECT_NEAR(k(c.inverse.command(w)), w, 0.01 * w_big) << w;
    }
    EXPECT_DOUBLE_EQ(c.inverse.command(0.0), c.offset);
    EXPECT_DOUBLE_EQ(c.inverse.command(std::nan("")), c.offset);
    std::printf("%s: dead zone [%.5f, %.5f] (true [%.3f, %.3f]), offset %.5f, gains %.4f / %.4f "
                "(true 2 / 1.6)\n", position ? "position" : "velocity", c.dead_zone_low,
                c.dead_zone_high, k.low, k.high, c.offset, c.gain_positive, c.gain_negative);
  }
}

TEST(GainCurve, CompensationIsAllocationFreeAndNoexcept) {
  const Recording r = run(Curve{}, {});
  const id::GainCurve c = id::analyze_gain_curve(r.t, r.u, r.w, {});
  static_assert(noexcept(c.inverse.command(0.1)));
  double sum = 0.0;
  mla::test::AllocationScope scope;
  for (int i = -1000; i <= 1000; ++i) sum += c.inverse.command(1e-3 * i);
  EXPECT_EQ(scope.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
  // Beyond the swept range the command saturates at the range's end (never extrapolated).
  EXPECT_DOUBLE_EQ(c.inverse.command(10.0), c.inverse.command(c.inverse.w_max));
  EXPECT_DOUBLE_EQ(c.inverse.command(-10.0), c.inverse.command(c.inverse.w_min));
}

TEST(GainCurve, ACurvedGainIsInvertedByTheCubic) {
  // Flow gain rising with the opening: w = 2 x + 8 x^2 beyond the dead zone edge (x = u - edge).
  auto k = [](double u) {
    const Curve lin;
    if (u > lin.high) return 2.0 * (u - lin.high) + 8.0 * (u - lin.high) * (u - lin.high);
    if (u < lin.low) return 1.6 * (u - lin.low) - 6.0 * (u - lin.low) * (u - lin.low);
    return 0.0;
  };
  const Recording r = run(k, {});
  const id::GainCurve c = id::analyze_gain_curve(r.t, r.u, r.w, {});
  // The cubic's extrapolation to w = 0 of the square-root-like inverse: within half a step.
  EXPECT_NEAR(c.dead_zone_low, -0.012, 5e-4);
  EXPECT_NEAR(c.dead_zone_high, 0.02, 5e-4);
  for (double w = -0.1; w <= 0.3; w += 0.01)
    if (std::abs(w) > 1e-9) {
      EXPECT_NEAR(k(c.inverse.command(w)), w, 0.01 * 0.3) << w;
    }
}

TEST(GainCurve, NonMonotonicCurveIsAnError) {
  auto k = [](double u) {
    const Curve lin;
    const double w = lin(u);
    return u > 0.06 && u < 0.09 ? 0.5 * w : w;  // a sag of the flow between 6 and 9 %
  };
  const Recording r = run(k, {});
  try {
    (void)id::analyze_gain_curve(r.t, r.u, r.w, {});
    ADD_FAILURE() << "a non-monotonic curve was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("non-monotonic gain curve"), std::string::npos) << m;
    EXPECT_NE(m.find("at u = 0.07"), std::string::npos) << m;
  }
}

TEST(GainCurve, RefusesBadRecordings) {
  const Recording r = run(Curve{}, {});
  auto fails = [](auto&& call, const std::string& text) {
    mla::test::expect_invalid_argument(call, text);
  };
  Recording big = r;
  big.u[100] = 1.5;
  fails([&] { (void)id::analyze_gain_curve(big.t, big.u, big.w, {}); },
        "outside the valve's range");
  Recording still = r;
  for (double& w : still.w) w = 0.0;
  fails([&] { (void)id::analyze_gain_curve(still.t, still.u, still.w, {}); }, "never moves");
  Recording one_sided = r;
  for (double& w : one_sided.w) w = std::max(w, 0.0);
  fails([&] { (void)id::analyze_gain_curve(one_sided.t, one_sided.u, one_sided.w, {}); },
        "negative velocity");
  id::GainCurveOptions o;
  o.degree = 9;
  fails([&] { (void)id::analyze_gain_curve(r.t, r.u, r.w, o); }, "degree 9 out of range");
  id::SweepDesign d;
  d.fine_range = 0.5;
  fails([&] { (void)id::sweep_levels(d); }, "fine range 0.5 out of range");
}

}  // namespace
