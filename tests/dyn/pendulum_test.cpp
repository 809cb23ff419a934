// The free Style 80 pendulum: its small-oscillation period from the dynamics against the compound
// pendulum's closed form T = 2 pi sqrt(J / (m g l)) from the arm file's numbers (parallel-axis
// theorem about the joint-4 axis); the chosen inertias against the thesis' Table 3.4; the swing
// simulated by RK4 from a 1 deg release (zero crossings) and its damping; and the gravity
// equilibrium on a tilted deck, which must be the kinematic model's (readings theta = 0).
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "mla/kin/loading_arm.hpp"
#include "test_util.hpp"

namespace mla::dyn {
namespace {

using test::kDeg;
using test::kPi;

constexpr double kG = 9.81;

// Rx(alpha) Tx(d) Rz(theta) Tz(r), written out (not the module's transform).
Eigen::Isometry3d dh(const kin::DhJoint& j, double q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const double t = q + j.theta_offset_rad;
  Eigen::Matrix3d Rx, Rz;
  Rx << 1, 0, 0, 0, std::cos(j.alpha_rad), -std::sin(j.alpha_rad), 0, std::sin(j.alpha_rad),
      std::cos(j.alpha_rad);
  Rz << std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t), 0, 0, 0, 1;
  X.linear() = Rx * Rz;
  X.translation() = Eigen::Vector3d(j.d_m, 0, 0) + j.r_m * X.linear().col(2);
  return X;
}

// The compound pendulum about z_4 (links 4 and 5, the swivel at gamma), from the arm file's data:
// J about the axis by the parallel-axis theorem and the first moment m l (the distance of the
// centre of mass from the axis).
struct Pendulum {
  double J = 0.0;         // kg m^2
  double m_l = 0.0;       // kg m
  double period_s = 0.0;  // 2 pi sqrt(J / (m g l))
};
Pendulum closed_form(const kin::ArmModel& arm, double gamma) {
  const kin::LoadingArmInertia& in = *arm.inertia;
  const Eigen::Isometry3d X_45 = dh(arm.chain.joints[4], gamma);
  Pendulum p;
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  const auto add = [&](const kin::BodyInertia& b, const Eigen::Isometry3d& X_4b) {
    const Eigen::Vector3d c = X_4b * b.com_m;
    const Eigen::Matrix3d I = X_4b.linear() * b.inertia_com_kgm2 * X_4b.linear().transpose();
    p.J += I(2, 2) + b.mass_kg * (c.x() * c.x() + c.y() * c.y());
    moment += b.mass_kg * c.head<2>();
  };
  add(in.links[3], Eigen::Isometry3d::Identity());
  add(in.links[4], X_45);
  p.m_l = moment.norm();
  p.period_s = 2.0 * kPi * std::sqrt(p.J / (kG * p.m_l));
  return p;
}

Coordinates random_arm_coordinates(core::Random& rng) {
  Coordinates q(kLoadingArmCoordinates);
  q << rng.uniform(-1.0, 1.0), rng.uniform(0.0, 1.5), rng.uniform(0.0, 1.5), 0.0,
      rng.uniform(-1.5, 1.5);
  return q;
}

TEST(DynPendulum, PeriodMatchesTheCompoundPendulum) {
  core::Random rng(401);
  for (const char* name : {"olaf", "dcma"}) {
    const kin::ArmModel arm = kin::load_builtin_loading_arm(name);
    const Multibody m = loading_arm_multibody(arm);
    double worst = 0.0;
    for (int c = 0; c < test::scaled(10); ++c) {
      const Coordinates q = random_arm_coordinates(rng);
      const Pendulum p = closed_form(arm, q[kGamma]);
      const double T = style80_period_s(m, q, kG);
      worst = std::max(worst, std::abs(T - p.period_s) / p.period_s);
    }
    EXPECT_LT(worst, 1e-6) << name;
    std::printf("%s: Style 80 period vs 2 pi sqrt(J / m g l): %.3g relative\n", name, worst);
  }
}

// Table 3.4 (computed): OLAF 1.50 s, DCMA 3.70 s; the chosen inertias within 5 %.
TEST(DynPendulum, ChosenInertiasGiveTheThesisPeriods) {
  for (const auto& [name, thesis_s] : {std::pair{"olaf", 1.50}, std::pair{"dcma", 3.70}}) {
    const kin::ArmModel arm = kin::load_builtin_loading_arm(name);
    const Pendulum p = closed_form(arm, 0.0);
    const double T = style80_period_s(loading_arm_multibody(arm),
                                      coordinates_from_readings(arm.parking, {}), kG);
    EXPECT_NEAR(T, thesis_s, 0.05 * thesis_s) << name;
    EXPECT_NEAR(p.period_s, thesis_s, 0.05 * thesis_s) << name;
    std::printf("%s: Style 80 period %.4f s (closed form %.4f s; thesis Table 3.4: %.2f s)\n", name,
                T, p.period_s, thesis_s);
  }
}

// The angle theta_deck through its upward zero crossings [s], linearly interpolated.
std::vector<double> upward_crossings(const std::vector<double>& theta, double h) {
  std::vector<double> t;
  for (std::size_t i = 1; i < theta.size(); ++i) {
    if (theta[i - 1] < 0.0 && theta[i] >= 0.0) {
      t.push_back(h * (static_cast<double>(i - 1) + theta[i - 1] / (theta[i - 1] - theta[i])));
    }
  }
  return t;
}

// Released from 1 deg on a level deck, the other joints held, the Style 80 swings (RK4 at 2 ms)
// with the period of the closed form (corrected for the amplitude: T0 (1 + theta0^2 / 16)), and
// its bearing damping, 2 % of critical, takes the energy -integral c qd^2 dt.
TEST(DynPendulum, FreeSwingHasThePeriodAndTheDamping) {
  for (const char* name : {"olaf", "dcma"}) {
    const kin::ArmModel arm = kin::load_builtin_loading_arm(name);
    const Multibody damped = loading_arm_multibody(arm);
    const Pendulum p = closed_form(arm, 0.0);
    const double c = damped.free_damping_nms_rad[kThetaDeck];
    const double zeta = c / (2.0 * std::sqrt(p.J * kG * p.m_l));
    EXPECT_NEAR(zeta, 0.02, 0.001) << name << ": the file's damping is 2 % of critical";
    Multibody undamped = damped;
    undamped.free_damping_nms_rad[kThetaDeck] = 0.0;
    Coordinates held(kLoadingArmCoordinates);
    held << 0.1, 0.9, 0.6, 0.0, 0.3;
    const BaseMotion level;
    const auto prescribed = [&](double) {
      return PrescribedMotion{held, Coordinates::Zero(5), Coordinates::Zero(5), level};
    };
    const double theta0 = 1.0 * kDeg, h = 2e-3;
    const int steps = static_cast<int>(4.0 * p.period_s / h);  // 4 upward crossings
    for (const Multibody* m : std::array<const Multibody*, 2>{&undamped, &damped}) {
      Coordinates q = held, qd = Coordinates::Zero(5);
      q[kThetaDeck] = theta0;
      const double E0 = kinetic_energy(*m, q, qd) + potential_energy(*m, q, level.gravity_m_s2);
      double dissipated = 0.0, previous_power = 0.0;
      std::vector<double> theta{q[kThetaDeck]};
      for (int s = 0; s < steps; ++s) {
        rk4_free_step(*m, s * h, h, q, qd, prescribed);
        theta.push_back(q[kThetaDeck]);
        const double power = c * qd[kThetaDeck] * qd[kThetaDeck];
        dissipated += 0.5 * h * (previous_power + power);  // trapezoid
        previous_power = power;
        for (int k : {kPhi, kAlpha, kBeta, kGamma}) ASSERT_EQ(q[k], held[k]);
      }
      const std::vector<double> up = upward_crossings(theta, h);
      ASSERT_GE(up.size(), 4U) << name;
      const double period = (up.back() - up.front()) / static_cast<double>(up.size() - 1);
      const double E1 = kinetic_energy(*m, q, qd) + potential_energy(*m, q, level.gravity_m_s2);
      if (m == &undamped) {
        const double expected = p.period_s * (1.0 + theta0 * theta0 / 16.0);
        EXPECT_NEAR(period, expected, 1e-6 * expected) << name;
        std::printf("%s: simulated free swing %.6f s, closed form %.6f s (%.2g relative)\n", name,
                    period, expected, std::abs(period - expected) / expected);
      } else {
        // The damped period T0 / sqrt(1 - zeta^2), and the energy balance.
        const double expected =
            p.period_s * (1.0 + theta0 * theta0 / 16.0) / std::sqrt(1.0 - zeta * zeta);
        EXPECT_NEAR(period, expected, 1e-4 * expected) << name;
        const double swing_energy = p.m_l * kG * (1.0 - std::cos(theta0));
        EXPECT_NEAR(E0 - E1, dissipated, 1e-5 * swing_energy) << name;
        EXPECT_GT(dissipated, 0.5 * swing_energy) << name;  // most of the swing is gone
        std::printf(
            "%s: damped swing %.6f s (expected %.6f s); dissipated %.6g J vs energy lost "
            "%.6g J\n",
            name, period, expected, dissipated, E0 - E1);
      }
    }
  }
}

// The Style 80 swinging while the slew, inboard, outboard and swivel joints move (quadratic
// trajectories) on a deck that turns and accelerates: rk4_free_step at 1 ms against a classical
// RK4 of the whole state (driven coordinates included, their accelerations prescribed) at
// 0.25 ms, written here. Both are 4th order: they agree to O(h^4); a stage evaluated at the wrong
// time or with the wrong driven state would leave an error of O(h) or O(h^2).
TEST(DynPendulum, SwingUnderMovingJointsMatchesAnIndependentIntegration) {
  const Multibody m = test::arm_model("olaf");
  BaseMotion deck;
  deck.omega_rad_s = Eigen::Vector3d(0.02, -0.03, 0.01);
  deck.omega_dot_rad_s2 = Eigen::Vector3d(0.01, 0.02, -0.01);
  deck.origin_accel_m_s2 = Eigen::Vector3d(0.3, -0.2, 0.5);
  Coordinates q0(5), v(5), a(5);
  q0 << 0.1, 0.9, 0.6, 0.0, 0.3;
  v << 0.05, -0.04, 0.06, 0.0, 0.1;
  a << -0.02, 0.03, -0.05, 0.0, 0.04;
  const auto prescribed = [&](double t) {
    return PrescribedMotion{q0 + v * t + 0.5 * a * t * t, v + a * t, a, deck};
  };
  const double duration = 2.0;
  // rk4_free_step at 1 ms.
  Coordinates q = q0, qd = v;
  q[kThetaDeck] = 2.0 * kDeg;
  qd[kThetaDeck] = 0.0;
  const Coordinates start_q = q, start_qd = qd;
  constexpr double h = 1e-3;
  for (int s = 0; s < static_cast<int>(duration / h + 0.5); ++s) {
    rk4_free_step(m, s * h, h, q, qd, prescribed);
  }
  // The reference: RK4 of x = (q, qd), x' = (qd, a with the free entry from free_accelerations).
  const auto rate = [&](const Coordinates& x, const Coordinates& xd, Coordinates& dx,
                        Coordinates& dxd) {
    dx = xd;
    dxd = free_accelerations(m, x, xd, a, deck);
  };
  Coordinates x = start_q, xd = start_qd;
  constexpr double hr = 2.5e-4;
  Coordinates k1(5), l1(5), k2(5), l2(5), k3(5), l3(5), k4(5), l4(5);
  for (int s = 0; s < static_cast<int>(duration / hr + 0.5); ++s) {
    rate(x, xd, k1, l1);
    rate(x + 0.5 * hr * k1, xd + 0.5 * hr * l1, k2, l2);
    rate(x + 0.5 * hr * k2, xd + 0.5 * hr * l2, k3, l3);
    rate(x + hr * k3, xd + hr * l3, k4, l4);
    x += (hr / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    xd += (hr / 6.0) * (l1 + 2.0 * l2 + 2.0 * l3 + l4);
  }
  const PrescribedMotion end = prescribed(duration);
  for (int k : {kPhi, kAlpha, kBeta, kGamma}) {
    EXPECT_NEAR(q[k], end.q[k], 1e-12);
    EXPECT_NEAR(x[k], end.q[k], 1e-10);
  }
  EXPECT_NEAR(q[kThetaDeck], x[kThetaDeck], 1e-9);
  EXPECT_NEAR(qd[kThetaDeck], xd[kThetaDeck], 1e-8);
  EXPECT_GT(std::abs(q[kThetaDeck] - start_q[kThetaDeck]), 1e-3);  // it did swing
  std::printf("Style 80 under moving joints: rk4_free_step vs reference %.3g rad, %.3g rad/s\n",
              std::abs(q[kThetaDeck] - x[kThetaDeck]), std::abs(qd[kThetaDeck] - xd[kThetaDeck]));
}

// On a tilted deck the Style 80 hangs at the kinematic model's equilibrium: the readings' theta = 0
// (theta_deck = -s_eq) zeroes its gravity torque, stably, whatever the other joints.
TEST(DynPendulum, GravityEquilibriumOnATiltedDeckIsTheKinematicModels) {
  core::Random rng(404);
  for (const char* name : {"olaf", "dcma"}) {
    const kin::ArmModel arm = kin::load_builtin_loading_arm(name);
    const Multibody m = loading_arm_multibody(arm);
    const double scale = closed_form(arm, 0.0).m_l * kG;
    double worst = 0.0, off = 0.0;
    for (int c = 0; c < test::scaled(100); ++c) {
      kin::JointReadings r;
      r.phi_rad = rng.uniform(-1.0, 1.0);
      r.alpha_rad = rng.uniform(0.0, 1.5);
      r.beta_rad = rng.uniform(0.0, 1.5);
      r.gamma_rad = rng.uniform(-1.5, 1.5);
      r.theta_rad = 0.0;
      const kin::FlngAttitude att{rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15),
                                  rng.uniform(-kPi, kPi)};
      BaseMotion base;
      base.gravity_m_s2 = -kG * kin::vertical_in_0(att);
      Coordinates q = coordinates_from_readings(r, att);
      const Coordinates zero = Coordinates::Zero(5);
      worst = std::max(worst, std::abs(split(m, q, zero, base).G[kThetaDeck]) / scale);
      // Stable: a deflection meets a restoring torque (the actuator would have to push back).
      Coordinates qp = q;
      qp[kThetaDeck] += 1e-3;
      EXPECT_GT(split(m, qp, zero, base).G[kThetaDeck], 0.0);
      // Ignoring the tilt (theta_deck = theta) would leave a torque.
      q[kThetaDeck] = 0.0;
      off = std::max(off, std::abs(split(m, q, zero, base).G[kThetaDeck]) / scale);
      // And the readings map back.
      const kin::JointReadings back =
          readings_from_coordinates(coordinates_from_readings(r, att), att);
      EXPECT_NEAR(back.theta_rad, 0.0, 1e-15);
      EXPECT_NEAR(back.beta_rad, r.beta_rad, 1e-15);
    }
    EXPECT_LT(worst, 1e-9) << name;
    EXPECT_GT(off, 1e-2) << name;
    std::printf("%s: Style 80 gravity torque at theta = 0 on a tilted deck: %.3g of m g l\n", name,
                worst);
  }
}

}  // namespace
}  // namespace mla::dyn
