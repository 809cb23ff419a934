// The torque study (thesis Sec. 3.3.3.2): the quintic interpolation of the joint references is
// exact, the recorded split sums to Newton-Euler, the free Style 80's RK4 integration converges
// at fourth order, the spectra keep the variance (Parseval), the summary follows from the series,
// and the balanced arm's gravity torques vanish where the design says.
#include "mla/sim/dynamics_study.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>

#include "../test_scale.hpp"
#include "mla/core/random.hpp"
#include "mla/sim/scenario_file.hpp"

namespace mla::sim {
namespace {

// A short scenario: `duration_s` simulated, `warmup_s` excluded from the statistics.
PursuitScenario short_scenario(const char* name, double duration_s, double warmup_s) {
  PursuitScenario s = builtin_pursuit_scenario(name);
  s.duration_s = duration_s;
  s.warmup_s = warmup_s;
  return s;
}

TEST(DynamicsStudy, QuinticHermiteMatchesTheEndsAndReproducesQuintics) {
  core::Random rng(12);
  const int cases = 200 * static_cast<int>(test::scale());
  for (int c = 0; c < cases; ++c) {
    double k[6];
    for (double& x : k) x = rng.uniform(-2.0, 2.0);
    const double h = rng.uniform(0.01, 1.0);
    const auto poly = [&](double t) {
      return QuinticSample{k[0] + t * (k[1] + t * (k[2] + t * (k[3] + t * (k[4] + t * k[5])))),
                           k[1] + t * (2 * k[2] + t * (3 * k[3] + t * (4 * k[4] + t * 5 * k[5]))),
                           2 * k[2] + t * (6 * k[3] + t * (12 * k[4] + t * 20 * k[5]))};
    };
    const QuinticSample a = poly(0.0), b = poly(h);
    for (double s : {0.0, 0.1, 0.37, 0.5, 0.81, 1.0}) {
      const QuinticSample x = quintic_hermite(a.p, a.v, a.a, b.p, b.v, b.a, h, s * h);
      const QuinticSample ref = poly(s * h);
      EXPECT_NEAR(x.p, ref.p, 1e-9);
      EXPECT_NEAR(x.v, ref.v, 1e-8 / h);
      EXPECT_NEAR(x.a, ref.a, 1e-7 / (h * h));
    }
  }
}

TEST(DynamicsStudy, SplitSumsToNewtonEulerAndTheBalancedArmFeelsNoGravityTorque) {
  const PursuitScenario s = short_scenario("dcma-reference-sea", 10.0, 2.0);
  const DynamicsStudyResult r = run_dynamics_study(s, {});
  const DynamicsStudySeries& x = r.series;
  ASSERT_EQ(x.t.size(), static_cast<std::size_t>(std::llround(10.0 / 0.03)));
  double scale = 0.0;
  for (int a = 0; a < 4; ++a) {
    const JointTorqueSeries& j = x.joints[a];
    for (std::size_t i = 0; i < x.t.size(); ++i) {
      const double sum = j.tau_M[i] + j.tau_V[i] + j.tau_G[i] + j.tau_B[i];
      EXPECT_NEAR(j.tau[i], sum, 1e-9 * (1.0 + std::fabs(j.tau[i])));
      ASSERT_TRUE(std::isfinite(j.tau[i]));
      scale = std::max(scale, std::fabs(j.tau[i]));
    }
  }
  EXPECT_GT(scale, 1e3);  // a full-scale arm in motion: kN m
  EXPECT_LT(r.split_residual_max_nm, 1e-6);
  EXPECT_LT(r.free_joint_residual_max_nm, 1e-6);
  // The counterweights balance the inboard and outboard joints for every attitude; the slew
  // feels the deck's tilt.
  for (int a : {1, 2}) EXPECT_LT(r.joints[a].gravity_peak_nm, 1e-6 * scale);
  EXPECT_GT(r.joints[0].gravity_peak_nm, 10.0);
}

TEST(DynamicsStudy, ArmHeldOnALevelDeckStaysInEquilibrium) {
  // A sine scenario: the deck is level and at rest; the arm held, the Style 80 starts in its
  // gravity equilibrium and must stay there, every torque constant and equal to gravity's.
  DynamicsStudyOptions o;
  o.hold_joints = true;
  const DynamicsStudyResult r = run_dynamics_study(short_scenario("olaf-sine", 5.0, 0.0), o);
  for (std::size_t i = 0; i < r.series.t.size(); ++i) {
    EXPECT_NEAR(r.series.theta_rad[i], 0.0, 1e-9);
    for (const JointTorqueSeries& j : r.series.joints) {
      EXPECT_NEAR(j.tau[i], j.tau_gravity[i], 1e-9);
      EXPECT_NEAR(j.tau[i], j.tau[0], 1e-9);
    }
  }
  EXPECT_LT(r.swing_amplitude_deg, 1e-6);
}

TEST(DynamicsStudy, Style80IntegrationConvergesAtFourthOrder) {
  // The deck moves (reference sea), the arm is held: the Style 80 swings. Halving the RK4 step
  // divides the error by ~16; the step of the study (5 ms) is then accurate to ~1e-8 rad.
  const PursuitScenario s = short_scenario("olaf-reference-sea", 6.0, 0.0);
  std::array<std::vector<double>, 3> theta;
  const double steps[] = {0.03, 0.015, 0.0075};
  for (int i = 0; i < 3; ++i) {
    DynamicsStudyOptions o;
    o.hold_joints = true;
    o.max_step_s = steps[i];
    theta[i] = run_dynamics_study(s, o).series.theta_deck_rad;
  }
  double e1 = 0.0, e2 = 0.0, swing = 0.0;
  for (std::size_t k = 0; k < theta[0].size(); ++k) {
    e1 = std::max(e1, std::fabs(theta[0][k] - theta[2][k]));
    e2 = std::max(e2, std::fabs(theta[1][k] - theta[2][k]));
    swing = std::max(swing, std::fabs(theta[2][k] - theta[2][0]));
  }
  std::printf("Style 80 swing %.3g rad; error at 30 ms %.3g, at 15 ms %.3g rad\n", swing, e1, e2);
  EXPECT_GT(swing, 1e-3);                 // the deck does move the pendulum
  EXPECT_GT(e1 / e2, 8.0);                // fourth order: (30^4 - 7.5^4) / (15^4 - 7.5^4) = 17
  EXPECT_LT(e2, 1e-5 * swing);
}

TEST(DynamicsStudy, SpectraKeepTheVarianceAndTheSummaryFollowsFromTheSeries) {
  // 2 min: long enough for Welch's segments to resolve the torques' ~0.2 Hz (OLAF scale).
  const PursuitScenario s = short_scenario("olaf-reference-sea", 130.0, 10.0);
  DynamicsStudyOptions o;
  o.planner = PlannerKind::Reactive;
  o.max_step_s = 0.03;
  const DynamicsStudyResult r = run_dynamics_study(s, o);
  const DynamicsStudySeries& x = r.series;
  const auto first = static_cast<std::size_t>(
      std::lower_bound(x.t.begin(), x.t.end(), s.warmup_s) - x.t.begin());
  const double df = r.spectra.frequency_hz[1] - r.spectra.frequency_hz[0];
  for (int a = 0; a < 4; ++a) {
    const JointTorqueSeries& j = x.joints[a];
    std::vector<double> in;
    for (std::size_t i = first; i < x.t.size(); ++i) in.push_back(j.inertial(i));
    const double mean = std::accumulate(in.begin(), in.end(), 0.0) / static_cast<double>(in.size());
    double var = 0.0, sq_tau = 0.0, peak_in = 0.0, peak_tau = 0.0;
    for (std::size_t i = 0; i < in.size(); ++i) {
      var += (in[i] - mean) * (in[i] - mean);
      peak_in = std::max(peak_in, std::fabs(in[i]));
      const double tau = j.tau[first + i];
      sq_tau += tau * tau;
      peak_tau = std::max(peak_tau, std::fabs(tau));
    }
    var /= static_cast<double>(in.size());
    const double sq_in = var + mean * mean;  // the mean square
    // Parseval for Welch's estimate: the PSD integrates to the variance (within the Hann
    // window's and the segments' few percent).
    double integral = 0.0;
    for (double p : r.spectra.psd_nm2_hz[a]) integral += p * df;
    EXPECT_NEAR(integral, var, 0.15 * var) << "joint " << a;
    const JointTorqueSummary& m = r.joints[a];
    EXPECT_NEAR(m.inertial_rms_nm, std::sqrt(sq_in), 1e-9 * (1.0 + m.inertial_rms_nm));
    EXPECT_NEAR(m.tau_rms_nm, std::sqrt(sq_tau / static_cast<double>(in.size())),
                1e-9 * (1.0 + m.tau_rms_nm));
    EXPECT_DOUBLE_EQ(m.inertial_peak_nm, peak_in);
    EXPECT_DOUBLE_EQ(m.tau_peak_nm, peak_tau);
    EXPECT_NEAR(m.inertial_share_rms, m.inertial_rms_nm / m.tau_rms_nm, 1e-12);
    // 95 % of the (mean-free) PSD lies at or below f95, less than 95 % strictly below it.
    double below = 0.0, total = 0.0;
    for (std::size_t k = 1; k < r.spectra.frequency_hz.size(); ++k) {
      total += r.spectra.psd_nm2_hz[a][k];
      if (r.spectra.frequency_hz[k] < m.inertial_f95_hz - 0.5 * df) below += r.spectra.psd_nm2_hz[a][k];
    }
    EXPECT_LT(below, 0.95 * total);
    EXPECT_GT(m.inertial_f95_hz, 0.0);
    double above = 0.0;
    for (std::size_t k = 1; k < r.spectra.frequency_hz.size(); ++k) {
      if (r.spectra.frequency_hz[k] > r.first_mode_hz) above += r.spectra.psd_nm2_hz[a][k];
    }
    EXPECT_NEAR(m.inertial_above_mode_fraction, above / total, 1e-12);
  }
  // The outputs' contract.
  const auto dir = std::filesystem::temp_directory_path() / "mla_dynamics_study_test";
  std::filesystem::remove_all(dir);
  const auto files = write_dynamics_study(r, dir);
  EXPECT_EQ(files.size(), 7u);
  for (const auto& f : files) EXPECT_GT(std::filesystem::file_size(f), 100u) << f;
  const auto summary = nlohmann::json::parse(dynamics_study_summary_json(r));
  EXPECT_EQ(summary["arm"], "olaf");
  EXPECT_EQ(summary["first_structural_mode_hz"], 2.0);
  for (const char* joint : {"phi", "alpha", "beta", "gamma"}) {
    EXPECT_TRUE(summary["joints"][joint].contains("inertial_f95_hz"));
  }
  std::filesystem::remove_all(dir);
}

TEST(DynamicsStudy, RefusesBadOptionsBeforeWork) {
  const PursuitScenario s = short_scenario("olaf-sine", 20.0, 10.0);
  DynamicsStudyOptions o;
  o.max_step_s = 0.05;  // beyond T_e = 0.03 s
  EXPECT_THROW((void)run_dynamics_study(s, o), std::invalid_argument);
  o = {};
  o.gravity_m_s2 = std::nan("");
  EXPECT_THROW((void)run_dynamics_study(s, o), std::invalid_argument);
  // 1 s of statistics: fewer than 64 controller periods.
  EXPECT_THROW((void)run_dynamics_study(short_scenario("olaf-sine", 11.0, 10.0), {}),
               std::invalid_argument);
  EXPECT_THROW((void)first_structural_mode_hz("iiwa"), std::invalid_argument);
}

}  // namespace
}  // namespace mla::sim
