// Newton-Euler on the moving deck against a second, independent method: Lagrange's equations of
// all the bodies in the earth-fixed frame, differentiated exactly by automatic differentiation
// (lagrange_oracle.hpp), for the DCMA, the OLAF (its parallelogram a closed loop of coupled
// bodies), the iiwa and random trees. Each term of the thesis' split against the same oracle; the
// equivalence principle and Galilean invariance through the oracle; the parallelogram's loop
// closure and the tool pose against mla::kin.
#include <gtest/gtest.h>

#include <cstdio>

#include "lagrange_oracle.hpp"
#include "mla/kin/loading_arm.hpp"
#include "mla/sea/pose.hpp"
#include "test_util.hpp"

namespace mla::dyn {
namespace {

using test::EarthBase;
using test::kPi;
using test::lagrange_tau;

double relative_error(const Coordinates& a, const Coordinates& reference, double floor) {
  return (a - reference).cwiseAbs().maxCoeff() / test::inf_norm(reference, floor);
}

EarthBase random_earth_base(core::Random& rng) {
  EarthBase b;
  b.R0 = test::random_rotation(rng);
  b.p0 = test::random_vector(rng, 50.0);
  b.v0 = test::random_vector(rng, 5.0);
  b.a = test::random_vector(rng, 3.0);
  b.omega0 = test::random_vector(rng, 0.5);
  b.omega_dot0 = test::random_vector(rng, 1.0);
  return b;
}

// The states of a model: loading arms near their working range, other models anywhere.
struct State {
  Coordinates q, qd, qdd;
};
State random_state(core::Random& rng, const Multibody& m) {
  const int n = m.coordinate_count;
  return {test::random_coordinates(rng, n, kPi), test::random_coordinates(rng, n, 1.0),
          test::random_coordinates(rng, n, 2.0)};
}

// rnea against the oracle on random states and moving bases; returns the largest relative error.
double compare_with_lagrange(const Multibody& m, int cases, std::uint64_t seed) {
  core::Random rng(seed);
  double worst = 0.0;
  for (int c = 0; c < cases; ++c) {
    const State s = random_state(rng, m);
    const EarthBase base = random_earth_base(rng);
    const Coordinates reference = lagrange_tau(m, base, s.q, s.qd, s.qdd);
    const Coordinates tau = rnea(m, s.q, s.qd, s.qdd, base.base_motion());
    const double e = relative_error(tau, reference, 1e-12);
    EXPECT_LT(e, 1e-9) << m.name << " case " << c << "\nrnea     " << tau.transpose()
                       << "\nlagrange " << reference.transpose();
    worst = std::max(worst, e);
  }
  return worst;
}

// The oracle itself against a closed form: one body turning about z_0, its centre of mass at
// (l, 0, 0) in its frame, gravity -g y_0: tau = (m l^2 + I_zz) qdd + m g l cos q.
TEST(DynLagrangeOracle, MatchesACompoundPendulum) {
  Multibody m;
  m.name = "pendulum";
  m.coordinate_count = 1;
  m.body_count = 1;
  m.bodies[0].coupling[0] = 1.0;
  m.bodies[0].inertia.mass_kg = 2.0;
  m.bodies[0].inertia.com_m = Eigen::Vector3d(0.7, 0.0, 0.0);
  m.bodies[0].inertia.inertia_com_kgm2 = Eigen::Vector3d(0.1, 0.2, 0.3).asDiagonal();
  m.validate();
  EarthBase base;
  base.g = Eigen::Vector3d(0.0, -9.81, 0.0);
  Coordinates q(1), qd(1), qdd(1);
  q << 0.4;
  qd << 1.3;
  qdd << -0.8;
  const double expected = (2.0 * 0.49 + 0.3) * qdd[0] + 2.0 * 9.81 * 0.7 * std::cos(q[0]);
  EXPECT_NEAR(lagrange_tau(m, base, q, qd, qdd)[0], expected, 1e-12 * std::abs(expected));
}

TEST(DynLagrange, LoadingArmsOnTheMovingDeck) {
  for (const char* name : {"dcma", "olaf"}) {
    const double e = compare_with_lagrange(test::arm_model(name), test::scaled(100), 201);
    std::printf("%s vs Lagrange: max relative error %.3g\n", name, e);
  }
}

TEST(DynLagrange, IiwaOnAMovingBase) {
  const double e = compare_with_lagrange(test::arm_model("iiwa"), test::scaled(100), 202);
  std::printf("iiwa vs Lagrange: max relative error %.3g\n", e);
}

TEST(DynLagrange, RandomTreesOnAMovingBase) {
  core::Random rng(203);
  double worst = 0.0;
  for (int c = 0; c < test::scaled(60); ++c) {
    const int n = 1 + static_cast<int>(rng.index(kMaxCoordinates));
    const int bodies = 1 + static_cast<int>(rng.index(kMaxBodies));
    const Multibody m = test::random_tree(rng, n, bodies);
    worst = std::max(worst, compare_with_lagrange(m, 3, rng.next()));
  }
  std::printf("random trees vs Lagrange: max relative error %.3g\n", worst);
}

// The comparison has teeth: 1 % more mass on the OLAF's rod, or a base whose angular velocity or
// angular acceleration is dropped, shows against the oracle.
TEST(DynLagrange, DetectsAPerturbedModelOrBase) {
  core::Random rng(207);
  const Multibody m = test::arm_model("olaf");
  Multibody heavier = m;
  heavier.bodies[6].inertia.mass_kg *= 1.01;  // the rod
  const State s = random_state(rng, m);
  const EarthBase base = random_earth_base(rng);
  const Coordinates reference = lagrange_tau(m, base, s.q, s.qd, s.qdd);
  EXPECT_LT(relative_error(rnea(m, s.q, s.qd, s.qdd, base.base_motion()), reference, 1e-12), 1e-9);
  EXPECT_GT(relative_error(rnea(heavier, s.q, s.qd, s.qdd, base.base_motion()), reference, 1e-12),
            1e-5);
  BaseMotion no_spin = base.base_motion();
  no_spin.omega_rad_s.setZero();
  EXPECT_GT(relative_error(rnea(m, s.q, s.qd, s.qdd, no_spin), reference, 1e-12), 1e-5);
  BaseMotion no_turn = base.base_motion();
  no_turn.omega_dot_rad_s2.setZero();
  EXPECT_GT(relative_error(rnea(m, s.q, s.qd, s.qdd, no_turn), reference, 1e-12), 1e-5);
}

// Each term of the split by its own Lagrange evaluation: M's columns (unit accelerations), V (the
// rates and the base's angular velocity), G (gravity and the base's acceleration), B (the base's
// angular acceleration).
TEST(DynLagrange, EachSplitTermMatches) {
  core::Random rng(204);
  double worst_M = 0.0, worst_V = 0.0, worst_G = 0.0, worst_B = 0.0;
  for (const char* name : {"dcma", "olaf", "iiwa"}) {
    const Multibody m = test::arm_model(name);
    const int n = m.coordinate_count;
    const Coordinates zero = Coordinates::Zero(n);
    for (int c = 0; c < test::scaled(5); ++c) {
      const State s = random_state(rng, m);
      const EarthBase full = random_earth_base(rng);
      const DynamicsSplit sp = split(m, s.q, s.qd, full.base_motion());
      EarthBase rest = full;  // the base at rest and without gravity
      rest.v0.setZero();
      rest.a.setZero();
      rest.omega0.setZero();
      rest.omega_dot0.setZero();
      rest.g.setZero();
      for (int j = 0; j < n; ++j) {
        const Coordinates col = lagrange_tau(m, rest, s.q, zero, Coordinates::Unit(n, j));
        worst_M = std::max(worst_M, relative_error(sp.M.col(j), col, 1e-12));
      }
      EarthBase spin = rest;
      spin.omega0 = full.omega0;
      worst_V =
          std::max(worst_V, relative_error(sp.V, lagrange_tau(m, spin, s.q, s.qd, zero), 1e-9));
      EarthBase weight = rest;
      weight.g = full.g;
      weight.a = full.a;
      worst_G =
          std::max(worst_G, relative_error(sp.G, lagrange_tau(m, weight, s.q, zero, zero), 1e-9));
      EarthBase turn = rest;
      turn.omega_dot0 = full.omega_dot0;
      worst_B =
          std::max(worst_B, relative_error(sp.B, lagrange_tau(m, turn, s.q, zero, zero), 1e-9));
    }
  }
  EXPECT_LT(worst_M, 1e-9);
  EXPECT_LT(worst_V, 1e-9);
  EXPECT_LT(worst_G, 1e-9);
  EXPECT_LT(worst_B, 1e-9);
  std::printf("split vs Lagrange: M %.3g, V %.3g, G %.3g, B %.3g\n", worst_M, worst_V, worst_G,
              worst_B);
}

// A base acceleration a acts like gravity g - a (through the oracle, and rnea agrees); the base's
// linear velocity changes nothing (Galilean invariance of the oracle).
TEST(DynLagrange, EquivalencePrincipleAndGalileanInvariance) {
  core::Random rng(205);
  double worst_eq = 0.0, worst_gal = 0.0;
  for (const char* name : {"dcma", "olaf", "iiwa"}) {
    const Multibody m = test::arm_model(name);
    for (int c = 0; c < test::scaled(5); ++c) {
      const State s = random_state(rng, m);
      EarthBase accelerated = random_earth_base(rng);
      accelerated.v0.setZero();
      EarthBase equivalent = accelerated;
      equivalent.g = accelerated.g - accelerated.a;
      equivalent.a.setZero();
      const Coordinates tau_a = lagrange_tau(m, accelerated, s.q, s.qd, s.qdd);
      const Coordinates tau_g = lagrange_tau(m, equivalent, s.q, s.qd, s.qdd);
      worst_eq = std::max(worst_eq, relative_error(tau_a, tau_g, 1e-12));
      EXPECT_LT(relative_error(rnea(m, s.q, s.qd, s.qdd, equivalent.base_motion()), tau_a, 1e-12),
                1e-9);
      EarthBase moving = accelerated;
      moving.v0 = test::random_vector(rng, 20.0);
      worst_gal = std::max(worst_gal,
                           relative_error(lagrange_tau(m, moving, s.q, s.qd, s.qdd), tau_a, 1e-12));
      // The equivalence is not vacuous: the acceleration does load the joints.
      EarthBase no_accel = accelerated;
      no_accel.a.setZero();
      EXPECT_GT(relative_error(lagrange_tau(m, no_accel, s.q, s.qd, s.qdd), tau_a, 1e-12), 1e-3);
    }
  }
  EXPECT_LT(worst_eq, 1e-9);
  EXPECT_LT(worst_gal, 1e-9);
  std::printf("equivalence principle %.3g, Galilean invariance %.3g (relative)\n", worst_eq,
              worst_gal);
}

// The bridge from mla::sea: the FLNG's ZYX pose with its derivatives, the arm foot attached to it
// away from its origin (sea::frame_motion_from_pose, sea::attached_frame), then
// base_motion_from_arm_foot, give the torques of Lagrange's equations on that very time path
// (angles quadratic in time, the foot's position the vessel's plus R(t) offset).
TEST(DynLagrange, ArmFootMotionFromTheSeaModule) {
  core::Random rng(208);
  double worst = 0.0;
  for (const char* name : {"dcma", "olaf", "iiwa"}) {
    const Multibody m = test::arm_model(name);
    for (int c = 0; c < test::scaled(20); ++c) {
      sea::PoseState flng;
      for (int i = 0; i < 6; ++i) {
        const double big = i < 3 ? 10.0 : 0.3;
        flng.pose[i] = rng.uniform(-big, big);
        flng.rate[i] = rng.uniform(-big, big) * 0.2;
        flng.accel[i] = rng.uniform(-big, big) * 0.2;
      }
      const Eigen::Vector3d offset = test::random_vector(rng, 60.0);
      const sea::FrameMotion foot = sea::attached_frame(sea::frame_motion_from_pose(flng), offset,
                                                        Eigen::Matrix3d::Identity());
      EarthBase path;
      path.R0.setIdentity();
      path.p0 = Eigen::Vector3d(flng.pose.x, flng.pose.y, flng.pose.z);
      path.v0 = Eigen::Vector3d(flng.rate.x, flng.rate.y, flng.rate.z);
      path.a = Eigen::Vector3d(flng.accel.x, flng.accel.y, flng.accel.z);
      path.zyx.enabled = true;
      path.zyx.angles = Eigen::Vector3d(flng.pose.roll, flng.pose.pitch, flng.pose.yaw);
      path.zyx.rates = Eigen::Vector3d(flng.rate.roll, flng.rate.pitch, flng.rate.yaw);
      path.zyx.accels = Eigen::Vector3d(flng.accel.roll, flng.accel.pitch, flng.accel.yaw);
      path.zyx.offset = offset;
      const State s = random_state(rng, m);
      const Coordinates reference = lagrange_tau(m, path, s.q, s.qd, s.qdd);
      const Coordinates tau = rnea(m, s.q, s.qd, s.qdd, base_motion_from_arm_foot(foot, 9.81));
      const double e = relative_error(tau, reference, 1e-12);
      EXPECT_LT(e, 1e-9) << name << " case " << c;
      worst = std::max(worst, e);
    }
  }
  std::printf("sea arm-foot motion -> rnea vs Lagrange on the ZYX path: %.3g relative\n", worst);
}

// The parallelogram is a closed loop: the rod, hung from the crank pin with the inboard link's
// orientation, ends on the outboard link's extension at -c x_3 from the outboard joint (up to the
// constant lateral offset r_3 along the joint axes) for every alpha and beta. And the tree's tool
// frame is the kinematic model's coupler (Table 2.6 mapping of the readings).
TEST(DynLagrange, ParallelogramClosesAndToolIsTheCoupler) {
  core::Random rng(206);
  for (const char* name : {"dcma", "olaf"}) {
    const kin::ArmModel arm = kin::load_builtin_loading_arm(name);
    const Multibody m = loading_arm_multibody(arm);
    const double c = arm.inertia->crank_length_m;
    const double d3 = arm.geometry.d3_m, r3 = arm.geometry.r3_m;
    double worst_loop = 0.0, worst_tool = 0.0;
    for (int k = 0; k < test::scaled(100); ++k) {
      kin::JointReadings r;
      r.phi_rad = rng.uniform(-1.0, 1.0);
      r.alpha_rad = rng.uniform(-0.2, 1.6);
      r.beta_rad = rng.uniform(-0.3, 1.6);
      r.theta_rad = rng.uniform(-0.5, 0.5);
      r.gamma_rad = rng.uniform(-1.5, 1.5);
      const kin::FlngAttitude att{rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1),
                                  rng.uniform(-kPi, kPi)};
      const Coordinates q = coordinates_from_readings(r, att);
      std::array<double, kMaxCoordinates> qa{};
      for (int j = 0; j < m.coordinate_count; ++j) qa[static_cast<std::size_t>(j)] = q[j];
      std::array<test::Mat3<double>, kMaxBodies> R;
      std::array<test::Vec3<double>, kMaxBodies> p;
      test::tree_poses(m, qa, R, p);
      const auto col = [&](int body, int axis) {
        return Eigen::Vector3d(
            R[static_cast<std::size_t>(body)][0][static_cast<std::size_t>(axis)],
            R[static_cast<std::size_t>(body)][1][static_cast<std::size_t>(axis)],
            R[static_cast<std::size_t>(body)][2][static_cast<std::size_t>(axis)]);
      };
      const auto origin = [&](int body) {
        const auto& v = p[static_cast<std::size_t>(body)];
        return Eigen::Vector3d(v[0], v[1], v[2]);
      };
      // Bodies: 1 inboard (R_2), 2 outboard (R_3), 5 crank, 6 rod.
      const Eigen::Vector3d rod_end = origin(6) + d3 * col(6, 0);
      const Eigen::Vector3d extension = origin(2) - c * col(2, 0);
      const Eigen::Vector3d gap = rod_end - extension;
      const Eigen::Vector3d axis = col(1, 2);
      worst_loop = std::max(worst_loop, (gap - gap.dot(axis) * axis).norm());
      EXPECT_NEAR(std::abs(gap.dot(axis)), std::abs(r3), 1e-9);
      EXPECT_LT((col(6, 0) - col(1, 0)).norm(), 1e-12);  // the rod is parallel to the inboard link
      EXPECT_LT((col(5, 0) - col(2, 0)).norm(), 1e-12);  // the crank turns with the outboard link
      const Eigen::Isometry3d X_kin = kin::forward_kinematics(arm, r, att);
      const Eigen::Isometry3d X_dyn = body_poses(m, q).X_0tool;
      worst_tool = std::max(worst_tool, (X_kin.matrix() - X_dyn.matrix()).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst_loop, 1e-9 * d3) << name;
    EXPECT_LT(worst_tool, 1e-9 * d3) << name;
    std::printf("%s: loop closure %.3g m, tool vs kin %.3g\n", name, worst_loop, worst_tool);
  }
}

}  // namespace
}  // namespace mla::dyn
