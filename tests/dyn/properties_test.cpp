// Structural properties of the dynamics: M(q) symmetric positive definite; V from the Christoffel
// symbols of finite-difference derivatives of M; M-dot - 2C skew-symmetric; the split's own
// identity tau = M qdd + V + G + B; the counterweights' exact balance of the loading arms and the
// slew's gravity torque on a tilted deck in closed form; the energies by two methods; forward
// dynamics and the free joints' accelerations as inverses of Newton-Euler.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>

#include "lagrange_oracle.hpp"
#include "test_util.hpp"

namespace mla::dyn {
namespace {

using test::kPi;

std::vector<Multibody> arms() {
  return {test::arm_model("dcma"), test::arm_model("olaf"), test::arm_model("iiwa")};
}

// dM/dq_k by central differences (h chosen for ~1e-10 relative: truncation h^2, rounding 1/h).
std::array<MassMatrix, kMaxCoordinates> mass_derivatives(const Multibody& m, const Coordinates& q) {
  const int n = m.coordinate_count;
  const Coordinates zero = Coordinates::Zero(n);
  constexpr double h = 1e-5;
  std::array<MassMatrix, kMaxCoordinates> dM;
  for (int k = 0; k < n; ++k) {
    Coordinates qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    dM[static_cast<std::size_t>(k)] =
        (split(m, qp, zero, BaseMotion{}).M - split(m, qm, zero, BaseMotion{}).M) / (2.0 * h);
  }
  return dM;
}

// C_ij = sum_k c_ijk qd_k, c_ijk = 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i).
MassMatrix christoffel_C(const std::array<MassMatrix, kMaxCoordinates>& dM, const Coordinates& qd) {
  const int n = static_cast<int>(qd.size());
  MassMatrix C = MassMatrix::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const auto uk = static_cast<std::size_t>(k), uj = static_cast<std::size_t>(j),
                   ui = static_cast<std::size_t>(i);
        C(i, j) += 0.5 * (dM[uk](i, j) + dM[uj](i, k) - dM[ui](j, k)) * qd[k];
      }
  return C;
}

TEST(DynProperties, MassMatrixIsSymmetricPositiveDefinite) {
  core::Random rng(301);
  double worst_asym = 0.0, worst_cond = 0.0;
  std::vector<Multibody> models = arms();
  for (int c = 0; c < 10; ++c) {
    models.push_back(serial_multibody(
        test::random_serial_arm(rng, 1 + static_cast<int>(rng.index(kMaxCoordinates)))));
  }
  for (const Multibody& m : models) {
    for (int c = 0; c < test::scaled(50); ++c) {
      const int n = m.coordinate_count;
      const Coordinates q = test::random_coordinates(rng, n, kPi);
      const MassMatrix M =
          split(m, q, test::random_coordinates(rng, n, 1.0), test::random_base(rng)).M;
      const double scale = M.cwiseAbs().maxCoeff();
      worst_asym = std::max(worst_asym, (M - M.transpose()).cwiseAbs().maxCoeff() / scale);
      const Eigen::VectorXd eig =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(M)).eigenvalues();
      EXPECT_GT(eig[0], 1e-9 * eig[n - 1]) << m.name;
      worst_cond = std::max(worst_cond, eig[n - 1] / eig[0]);
    }
  }
  EXPECT_LT(worst_asym, 1e-13);
  std::printf("M: max relative asymmetry %.3g, worst condition number %.3g\n", worst_asym,
              worst_cond);
}

// On random trees (massless bodies, point masses on an axis) M may be singular, never indefinite.
TEST(DynProperties, MassMatrixOfRandomTreesIsSymmetricPositiveSemidefinite) {
  core::Random rng(302);
  for (int c = 0; c < test::scaled(100); ++c) {
    const Multibody m = test::random_tree(rng, 1 + static_cast<int>(rng.index(kMaxCoordinates)),
                                          1 + static_cast<int>(rng.index(kMaxBodies)));
    const int n = m.coordinate_count;
    const MassMatrix M =
        split(m, test::random_coordinates(rng, n, kPi), Coordinates::Zero(n), BaseMotion{}).M;
    const double scale = M.cwiseAbs().maxCoeff();
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-13 * scale);
    const Eigen::VectorXd eig =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(M)).eigenvalues();
    EXPECT_GT(eig[0], -1e-12 * scale);
  }
}

TEST(DynProperties, VelocityTermsAreTheChristoffelSymbolsAndMdotMinus2CIsSkew) {
  core::Random rng(303);
  double worst_V = 0.0, worst_skew = 0.0;
  std::vector<Multibody> models = arms();
  models.push_back(test::random_tree(rng, 6, 12));
  for (const Multibody& m : models) {
    const int n = m.coordinate_count;
    for (int c = 0; c < test::scaled(10); ++c) {
      const Coordinates q = test::random_coordinates(rng, n, kPi);
      const Coordinates qd = test::random_coordinates(rng, n, 1.0);
      const auto dM = mass_derivatives(m, q);
      const MassMatrix C = christoffel_C(dM, qd);
      const Coordinates V = split(m, q, qd, BaseMotion{}).V;
      worst_V = std::max(worst_V, (V - C * qd).cwiseAbs().maxCoeff() / test::inf_norm(V, 1e-12));
      // M-dot along qd by its own difference.
      constexpr double h = 1e-5;
      const MassMatrix Mdot = (split(m, q + h * qd, Coordinates::Zero(n), BaseMotion{}).M -
                               split(m, q - h * qd, Coordinates::Zero(n), BaseMotion{}).M) /
                              (2.0 * h);
      const MassMatrix N = Mdot - 2.0 * C;
      worst_skew = std::max(worst_skew, (N + N.transpose()).cwiseAbs().maxCoeff() /
                                            std::max(Mdot.cwiseAbs().maxCoeff(), 1e-12));
    }
  }
  EXPECT_LT(worst_V, 1e-7);
  EXPECT_LT(worst_skew, 1e-7);
  std::printf("V vs Christoffel: %.3g relative; (M-dot - 2C) + its transpose: %.3g relative\n",
              worst_V, worst_skew);
}

TEST(DynProperties, SplitSumsToNewtonEuler) {
  core::Random rng(304);
  double worst = 0.0;
  std::vector<Multibody> models = arms();
  for (int c = 0; c < 20; ++c) {
    models.push_back(test::random_tree(rng, 1 + static_cast<int>(rng.index(kMaxCoordinates)),
                                       1 + static_cast<int>(rng.index(kMaxBodies))));
  }
  for (const Multibody& m : models) {
    const int n = m.coordinate_count;
    for (int c = 0; c < test::scaled(20); ++c) {
      const Coordinates q = test::random_coordinates(rng, n, kPi);
      const Coordinates qd = test::random_coordinates(rng, n, 1.0);
      const Coordinates qdd = test::random_coordinates(rng, n, 2.0);
      const BaseMotion base = test::random_base(rng);
      const DynamicsSplit s = split(m, q, qd, base);
      const Coordinates tau = rnea(m, q, qd, qdd, base);
      const Coordinates sum = s.M * qdd + s.V + s.G + s.B;
      worst = std::max(worst, (sum - tau).cwiseAbs().maxCoeff() / test::inf_norm(tau, 1e-12));
    }
  }
  EXPECT_LT(worst, 1e-12);
  std::printf("M qdd + V + G + B vs rnea: %.3g relative\n", worst);
}

// The counterweights balance the loading arms exactly: gravity loads neither the inboard nor the
// outboard cylinder, whatever its direction and the configuration; the slew carries the moment of
// the whole arm's weight about its axis, -z_0 . (m c x g), with c the centre of mass (from the
// oracle's own kinematics).
TEST(DynProperties, CounterweightsBalanceTheLoadingArms) {
  core::Random rng(305);
  for (const char* name : {"dcma", "olaf"}) {
    const kin::ArmModel arm = kin::load_builtin_loading_arm(name);
    const Multibody m = loading_arm_multibody(arm);
    const double scale = m.total_mass_kg() * 9.81 * arm.geometry.d3_m;  // unbalanced torque scale
    double worst_balance = 0.0, worst_slew = 0.0, largest_slew = 0.0;
    for (int c = 0; c < test::scaled(200); ++c) {
      Coordinates q(kLoadingArmCoordinates);
      q << rng.uniform(-kPi, kPi), rng.uniform(-kPi, kPi), rng.uniform(-kPi, kPi),
          rng.uniform(-kPi, kPi), rng.uniform(-kPi, kPi);
      BaseMotion base;
      base.gravity_m_s2 = 9.81 * test::random_unit_vector(rng);
      const Coordinates G = split(m, q, Coordinates::Zero(5), base).G;
      worst_balance =
          std::max({worst_balance, std::abs(G[kAlpha]) / scale, std::abs(G[kBeta]) / scale});
      double mass = 0.0;
      const Eigen::Vector3d com = test::tree_com(m, q, &mass);
      const double slew = -Eigen::Vector3d::UnitZ().dot(mass * com.cross(base.gravity_m_s2));
      worst_slew = std::max(worst_slew, std::abs(G[kPhi] - slew) / scale);
      largest_slew = std::max(largest_slew, std::abs(slew));
    }
    EXPECT_LT(worst_balance, 1e-9) << name;
    EXPECT_LT(worst_slew, 1e-12) << name;
    EXPECT_GT(largest_slew, 1e-3 * scale) << name;  // the closed form is not trivially zero
    std::printf(
        "%s: inboard/outboard gravity torque %.3g of m g d3 = %.4g N m; slew vs closed "
        "form %.3g\n",
        name, worst_balance, scale, worst_slew);
  }
}

// The gravity term is the gradient of the potential energy (AD of the oracle's kinematics), and
// the module's energies and centre of mass agree with the oracle's.
TEST(DynProperties, GravityAndEnergiesByTwoMethods) {
  core::Random rng(306);
  double worst_G = 0.0, worst_U = 0.0, worst_T = 0.0, worst_TM = 0.0, worst_com = 0.0;
  std::vector<Multibody> models = arms();
  models.push_back(test::random_tree(rng, 8, 16));
  for (const Multibody& m : models) {
    const int n = m.coordinate_count;
    for (int c = 0; c < test::scaled(20); ++c) {
      const Coordinates q = test::random_coordinates(rng, n, kPi);
      const Coordinates qd = test::random_coordinates(rng, n, 1.0);
      const Eigen::Vector3d g = 9.81 * test::random_unit_vector(rng);
      BaseMotion base;
      base.gravity_m_s2 = g;
      double U = 0.0;
      const Coordinates dU = test::gravity_gradient(m, q, g, &U);
      const Coordinates G = split(m, q, qd, base).G;
      worst_G =
          std::max(worst_G, (G - dU).cwiseAbs().maxCoeff() / (m.total_mass_kg() * 9.81 * 1.0));
      const double U_dyn = potential_energy(m, q, g);
      worst_U = std::max(worst_U, std::abs(U_dyn - U) / (m.total_mass_kg() * 9.81 * 1.0));
      // T: the module's own recursion, 1/2 qd' M qd, and the oracle's Lagrangian without gravity.
      const double T = kinetic_energy(m, q, qd);
      const MassMatrix M = split(m, q, qd, BaseMotion{}).M;
      const double T_M = 0.5 * qd.dot(M * qd);
      test::EarthBase rest;
      rest.g.setZero();
      std::array<double, kMaxCoordinates> qa{}, qda{};
      for (int k = 0; k < n; ++k) {
        qa[static_cast<std::size_t>(k)] = q[k];
        qda[static_cast<std::size_t>(k)] = qd[k];
      }
      const double T_L = test::lagrangian(m, rest, qa, qda, 0.0);
      worst_TM = std::max(worst_TM, std::abs(T - T_M) / T);
      worst_T = std::max(worst_T, std::abs(T - T_L) / T);
      worst_com = std::max(worst_com, (centre_of_mass(m, q) - test::tree_com(m, q)).norm());
    }
  }
  EXPECT_LT(worst_G, 1e-12);
  EXPECT_LT(worst_U, 1e-12);
  EXPECT_LT(worst_TM, 1e-12);
  EXPECT_LT(worst_T, 1e-12);
  EXPECT_LT(worst_com, 1e-12);
  std::printf("G vs dU/dq %.3g, U %.3g, T vs 1/2 qd'M qd %.3g, T vs Lagrangian %.3g, COM %.3g m\n",
              worst_G, worst_U, worst_TM, worst_T, worst_com);
}

// forward_dynamics inverts Newton-Euler; free_accelerations gives the free joints the
// accelerations at which their generalized force is the damping alone, leaving the others.
TEST(DynProperties, ForwardDynamicsAndFreeAccelerationsInvertNewtonEuler) {
  core::Random rng(307);
  double worst_fd = 0.0, worst_free = 0.0;
  for (const Multibody& base_model : arms()) {
    for (int c = 0; c < test::scaled(30); ++c) {
      Multibody m = base_model;
      const int n = m.coordinate_count;
      for (int k = 0; k < n; ++k) {
        m.free[static_cast<std::size_t>(k)] = rng.bernoulli(0.5);
        m.free_damping_nms_rad[static_cast<std::size_t>(k)] = rng.uniform(0.0, 100.0);
      }
      const Coordinates q = test::random_coordinates(rng, n, kPi);
      const Coordinates qd = test::random_coordinates(rng, n, 1.0);
      const Coordinates qdd = test::random_coordinates(rng, n, 2.0);
      const BaseMotion base = test::random_base(rng);
      const Coordinates tau = rnea(m, q, qd, qdd, base);
      const Coordinates fd = forward_dynamics(m, q, qd, tau, base);
      worst_fd = std::max(worst_fd, (fd - qdd).cwiseAbs().maxCoeff() / test::inf_norm(qdd));
      const Coordinates a = free_accelerations(m, q, qd, qdd, base);
      const Coordinates t = rnea(m, q, qd, a, base);
      for (int k = 0; k < n; ++k) {
        const auto uk = static_cast<std::size_t>(k);
        if (m.free[uk]) {
          worst_free = std::max(worst_free, std::abs(t[k] + m.free_damping_nms_rad[uk] * qd[k]) /
                                                test::inf_norm(t, 1e-12));
        } else {
          EXPECT_EQ(a[k], qdd[k]);
        }
      }
    }
  }
  EXPECT_LT(worst_fd, 1e-9);
  EXPECT_LT(worst_free, 1e-10);
  std::printf("forward dynamics %.3g relative; free joints' residual force %.3g relative\n",
              worst_fd, worst_free);
}

}  // namespace
}  // namespace mla::dyn
