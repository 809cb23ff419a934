// Rigid multibody dynamics of the arms on the moving FLNG deck (thesis Sec. 3.3.3, eqs.
// 3.8-3.24): recursive Newton-Euler on a moving base, the thesis' split of the joint torques
// tau = M(q) qdd + V(q, qd) + G(q, gravity, base acceleration) + B(q, base angular acceleration)
// (eq. 3.8), each term by its own pass, and the forward dynamics of the free joints.
//
// The model is a tree of rigid bodies hung from the base frame R_0 by modified-DH transforms.
// A body's joint variable is a linear combination of the generalized coordinates q: a serial
// robot has one coordinate per body; a loading arm's counterweight parallelogram is a closed
// loop, opened into a tree whose crank and rod turn with combinations of the readings, so that
// every body's pose is a function of q and the generalized forces are exact for the closed
// chain (virtual work: tau_k = sum over bodies of coupling_k x the torque about its joint axis).
//
// Frames and units: R_0 is the arm foot on the FLNG deck (docs/notation.md). The base motion is
// the motion of R_0 relative to the earth-fixed frame, expressed in R_0. Angles [rad], lengths
// [m], masses [kg], torques [N m] (generalized forces of the coordinates).
//
// Real-time contract: rnea, split, the energies, the forward dynamics and the RK4 step use
// fixed-size storage, allocate nothing and throw nothing (tests/dyn/alloc_test.cpp,
// bench/dyn_bench.cpp). Models are validated once, when built.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>

#include "mla/kin/dh.hpp"
#include "mla/kin/inertia.hpp"

namespace mla::dyn {

inline constexpr int kMaxCoordinates = kin::kMaxDhJoints;  // 8
inline constexpr int kMaxBodies = 16;

// Generalized coordinates, rates [rad/s], accelerations [rad/s^2] or forces [N m].
using Coordinates = kin::DhVector;
// The inertia matrix M(q) [kg m^2], coordinate_count square.
using MassMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxCoordinates,
                  kMaxCoordinates>;

struct Body {
  std::string name;
  int parent = -1;       // index of the parent body (< this body's index), -1: the base R_0
  kin::DhJoint joint;    // X_{parent,body}(s) = Rx(alpha) Tx(d) Rz(s + theta_offset) Tz(r)
  // The joint variable s = sum_k coupling[k] q_k (all zero: a body fixed to its parent).
  std::array<double, kMaxCoordinates> coupling{};
  kin::BodyInertia inertia;  // in the body frame
};

struct Multibody {
  std::string name;
  int coordinate_count = 0;
  std::array<std::string, kMaxCoordinates> coordinate_names{};
  // Free (passive) coordinates: no actuator; their generalized force is the damping below.
  std::array<bool, kMaxCoordinates> free{};
  std::array<double, kMaxCoordinates> free_damping_nms_rad{};  // tau_k = -c_k qd_k when free
  int body_count = 0;
  std::array<Body, kMaxBodies> bodies{};
  // The tool (end-effector) frame, fixed in body `tool_body` (for figures and checks).
  int tool_body = -1;
  Eigen::Isometry3d X_body_tool = Eigen::Isometry3d::Identity();

  // Throws std::invalid_argument naming the body or coordinate: counts out of range, a parent
  // that does not precede its child, non-finite transforms or couplings, invalid inertia, a
  // coordinate that moves no body.
  void validate() const;
  [[nodiscard]] int free_count() const noexcept;
  [[nodiscard]] double total_mass_kg() const noexcept;
};

// Motion of the base R_0 relative to the earth-fixed frame, all in R_0 coordinates.
struct BaseMotion {
  Eigen::Vector3d omega_rad_s = Eigen::Vector3d::Zero();       // angular velocity
  Eigen::Vector3d omega_dot_rad_s2 = Eigen::Vector3d::Zero();  // angular acceleration
  // Classical acceleration of the origin of R_0 (second time derivative of its position in the
  // earth-fixed frame, expressed in R_0).
  Eigen::Vector3d origin_accel_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_m_s2{0.0, 0.0, -9.81};  // the gravity vector, in R_0
};

// Generalized forces tau(q, qd, qdd, base) [N m] by recursive Newton-Euler (eqs. 3.10-3.24):
// what the actuators of every coordinate must provide (free coordinates included).
[[nodiscard]] Coordinates rnea(const Multibody& model, const Coordinates& q,
                               const Coordinates& qd, const Coordinates& qdd,
                               const BaseMotion& base) noexcept;

// Eq. 3.8, each term by its own Newton-Euler pass (thesis eqs. 3.25-3.29):
//  - M column j: unit acceleration of coordinate j, everything else at rest, no gravity;
//  - V: the rates qd and the base's angular velocity (centrifugal and Coriolis terms);
//  - G: gravity and the base origin's acceleration (they enter as gravity - acceleration);
//  - B: the base's angular acceleration.
// tau = M qdd + V + G + B equals rnea() for every state.
struct DynamicsSplit {
  MassMatrix M;
  Coordinates V, G, B;
};
[[nodiscard]] DynamicsSplit split(const Multibody& model, const Coordinates& q,
                                  const Coordinates& qd, const BaseMotion& base) noexcept;

// Poses of every body frame in R_0 and of the tool frame.
struct BodyPoses {
  std::array<Eigen::Isometry3d, kMaxBodies> X_0b{};
  Eigen::Isometry3d X_0tool = Eigen::Isometry3d::Identity();
};
[[nodiscard]] BodyPoses body_poses(const Multibody& model, const Coordinates& q) noexcept;

// Kinetic energy [J] of the bodies relative to R_0, 1/2 qd' M(q) qd (a base at rest).
[[nodiscard]] double kinetic_energy(const Multibody& model, const Coordinates& q,
                                    const Coordinates& qd) noexcept;
// Potential energy [J] in the gravity field `gravity_m_s2` (in R_0): -sum m_b g . p_Gb.
[[nodiscard]] double potential_energy(const Multibody& model, const Coordinates& q,
                                      const Eigen::Vector3d& gravity_m_s2) noexcept;
// Centre of mass of all the bodies in R_0 [m].
[[nodiscard]] Eigen::Vector3d centre_of_mass(const Multibody& model,
                                             const Coordinates& q) noexcept;

// Forward dynamics with every coordinate driven by `tau`: qdd = M^-1 (tau - V - G - B).
[[nodiscard]] Coordinates forward_dynamics(const Multibody& model, const Coordinates& q,
                                           const Coordinates& qd, const Coordinates& tau,
                                           const BaseMotion& base) noexcept;

// The free coordinates' accelerations when the others follow `qdd` (their entries are kept; the
// free entries of `qdd` are ignored and replaced): M_ff qdd_f = -c_f qd_f - (tau_f at qdd_f = 0).
[[nodiscard]] Coordinates free_accelerations(const Multibody& model, const Coordinates& q,
                                             const Coordinates& qd, const Coordinates& qdd,
                                             const BaseMotion& base) noexcept;

// The prescribed part of the motion at an instant: the driven coordinates' q, qd, qdd (the free
// entries are ignored) and the base motion.
struct PrescribedMotion {
  Coordinates q, qd, qdd;
  BaseMotion base;
};

// One classical Runge-Kutta step of h seconds of the free coordinates, the driven ones following
// `prescribed(t)` (a callable double -> PrescribedMotion, evaluated at t, t + h/2 and t + h).
// On return q and qd hold the state at t + h (driven entries from prescribed(t + h)).
template <class Prescribed>
void rk4_free_step(const Multibody& model, double t_s, double h_s, Coordinates& q,
                   Coordinates& qd, Prescribed&& prescribed) noexcept {
  const int n = model.coordinate_count;
  const auto rates = [&](const PrescribedMotion& p, const Coordinates& qs, const Coordinates& qds,
                         Coordinates& dq, Coordinates& dqd) {
    Coordinates qq = p.q, qqd = p.qd;
    for (int k = 0; k < n; ++k) {
      if (model.free[static_cast<std::size_t>(k)]) {
        qq[k] = qs[k];
        qqd[k] = qds[k];
      }
    }
    dq = qqd;
    dqd = free_accelerations(model, qq, qqd, p.qdd, p.base);
  };
  const PrescribedMotion p0 = prescribed(t_s);
  const PrescribedMotion ph = prescribed(t_s + 0.5 * h_s);
  const PrescribedMotion p1 = prescribed(t_s + h_s);
  Coordinates k1q(n), k1v(n), k2q(n), k2v(n), k3q(n), k3v(n), k4q(n), k4v(n);
  rates(p0, q, qd, k1q, k1v);
  rates(ph, q + 0.5 * h_s * k1q, qd + 0.5 * h_s * k1v, k2q, k2v);
  rates(ph, q + 0.5 * h_s * k2q, qd + 0.5 * h_s * k2v, k3q, k3v);
  rates(p1, q + h_s * k3q, qd + h_s * k3v, k4q, k4v);
  const Coordinates q_next = q + (h_s / 6.0) * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
  const Coordinates qd_next = qd + (h_s / 6.0) * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  for (int k = 0; k < n; ++k) {
    const bool is_free = model.free[static_cast<std::size_t>(k)];
    q[k] = is_free ? q_next[k] : p1.q[k];
    qd[k] = is_free ? qd_next[k] : p1.qd[k];
  }
}

}  // namespace mla::dyn
