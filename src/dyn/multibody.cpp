#include "mla/dyn/multibody.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

namespace mla::dyn {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// The joint transforms of every body at q, computed once and shared by the passes of a split.
struct JointFrames {
  std::array<Matrix3d, kMaxBodies> R;  // R_{parent,body}
  std::array<Vector3d, kMaxBodies> t;  // body origin in the parent frame
};

double joint_variable(const Body& b, const Coordinates& x, int n) noexcept {
  double s = 0.0;
  for (int k = 0; k < n; ++k) s += b.coupling[static_cast<std::size_t>(k)] * x[k];
  return s;
}

JointFrames joint_frames(const Multibody& m, const Coordinates& q) noexcept {
  JointFrames f;
  for (int i = 0; i < m.body_count; ++i) {
    const Body& b = m.bodies[static_cast<std::size_t>(i)];
    const Eigen::Isometry3d X = kin::dh_transform(b.joint, joint_variable(b, q, m.coordinate_count));
    f.R[static_cast<std::size_t>(i)] = X.linear();
    f.t[static_cast<std::size_t>(i)] = X.translation();
  }
  return f;
}

// The inputs of one Newton-Euler pass: the joint rates and accelerations of every body
// (s-dot, s-ddot) and the base terms. `Velocities` false: every angular velocity is zero (the
// M, G and B passes), which drops the velocity-product terms.
struct PassInput {
  std::array<double, kMaxBodies> sd{}, sdd{};
  Vector3d omega0 = Vector3d::Zero();
  Vector3d omega_dot0 = Vector3d::Zero();
  Vector3d accel0 = Vector3d::Zero();  // origin acceleration minus gravity
};

template <bool Velocities>
Coordinates newton_euler(const Multibody& m, const JointFrames& f, const PassInput& in) noexcept {
  const int nb = m.body_count;
  std::array<Vector3d, kMaxBodies> w, wd, a, force, moment;
  std::array<bool, kMaxBodies> moving{};  // some acceleration or rate on this body
  const bool base_moving = !in.omega_dot0.isZero(0.0) || !in.accel0.isZero(0.0) ||
                           (Velocities && !in.omega0.isZero(0.0));
  // Forward: kinematics of every body (eqs. 3.10-3.15), then its inertial wrench at the origin
  // of its frame (eqs. 3.18-3.22).
  for (int i = 0; i < nb; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Body& b = m.bodies[ui];
    const int p = b.parent;
    const bool parent_moving = p < 0 ? base_moving : moving[static_cast<std::size_t>(p)];
    moving[ui] = parent_moving || in.sdd[ui] != 0.0 || (Velocities && in.sd[ui] != 0.0);
    if (!moving[ui]) {
      w[ui].setZero();
      wd[ui].setZero();
      a[ui].setZero();
      force[ui].setZero();
      moment[ui].setZero();
      continue;
    }
    const Vector3d& wp = p < 0 ? in.omega0 : w[static_cast<std::size_t>(p)];
    const Vector3d& wdp = p < 0 ? in.omega_dot0 : wd[static_cast<std::size_t>(p)];
    const Vector3d& ap = p < 0 ? in.accel0 : a[static_cast<std::size_t>(p)];
    const Matrix3d& R = f.R[ui];
    const Vector3d& t = f.t[ui];
    const Vector3d z = Vector3d::UnitZ();
    if constexpr (Velocities) {
      const Vector3d wp_b = R.transpose() * wp;
      w[ui] = wp_b + in.sd[ui] * z;
      wd[ui] = R.transpose() * wdp + wp_b.cross(in.sd[ui] * z) + in.sdd[ui] * z;
      a[ui] = R.transpose() * (ap + wdp.cross(t) + wp.cross(wp.cross(t)));
    } else {
      w[ui].setZero();
      wd[ui] = R.transpose() * wdp + in.sdd[ui] * z;
      a[ui] = R.transpose() * (ap + wdp.cross(t));
    }
    const kin::BodyInertia& I = b.inertia;
    const Vector3d& c = I.com_m;
    Vector3d a_com = a[ui] + wd[ui].cross(c);
    Vector3d n_com = I.inertia_com_kgm2 * wd[ui];
    if constexpr (Velocities) {
      a_com += w[ui].cross(w[ui].cross(c));
      n_com += w[ui].cross(I.inertia_com_kgm2 * w[ui]);
    }
    force[ui] = I.mass_kg * a_com;
    moment[ui] = n_com + c.cross(force[ui]);
  }
  // Backward: the wrench each joint transmits (eqs. 3.23-3.24 for the tree), projected on the
  // coordinates through the couplings.
  Coordinates tau = Coordinates::Zero(m.coordinate_count);
  std::array<bool, kMaxBodies> loaded = moving;
  for (int i = nb - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    if (!loaded[ui]) continue;
    const Body& b = m.bodies[ui];
    const double torque = moment[ui].z();
    for (int k = 0; k < m.coordinate_count; ++k) {
      tau[k] += b.coupling[static_cast<std::size_t>(k)] * torque;
    }
    if (b.parent >= 0) {
      const auto up = static_cast<std::size_t>(b.parent);
      const Vector3d f_p = f.R[ui] * force[ui];
      loaded[up] = true;  // a body at rest carries its children's wrench (zeroed above)
      force[up] += f_p;
      moment[up] += f.R[ui] * moment[ui] + f.t[ui].cross(f_p);
    }
  }
  return tau;
}

void set_rates(const Multibody& m, const Coordinates& qd, const Coordinates& qdd, PassInput& in) {
  for (int i = 0; i < m.body_count; ++i) {
    const Body& b = m.bodies[static_cast<std::size_t>(i)];
    in.sd[static_cast<std::size_t>(i)] = joint_variable(b, qd, m.coordinate_count);
    in.sdd[static_cast<std::size_t>(i)] = joint_variable(b, qdd, m.coordinate_count);
  }
}

// Column j of M: unit acceleration of coordinate j, everything else at rest (eq. 3.26).
Coordinates mass_column(const Multibody& m, const JointFrames& f, int j) noexcept {
  PassInput in;
  for (int i = 0; i < m.body_count; ++i) {
    in.sdd[static_cast<std::size_t>(i)] =
        m.bodies[static_cast<std::size_t>(i)].coupling[static_cast<std::size_t>(j)];
  }
  return newton_euler<false>(m, f, in);
}

std::string body_label(const Multibody& m, int i) {
  const std::string& name = m.bodies[static_cast<std::size_t>(i)].name;
  return "bodies[" + std::to_string(i) + "]" + (name.empty() ? "" : " (" + name + ")");
}

}  // namespace

void Multibody::validate() const {
  if (coordinate_count < 1 || coordinate_count > kMaxCoordinates) {
    throw std::invalid_argument(name + ": coordinate_count = " + std::to_string(coordinate_count) +
                                ": expected 1 to " + std::to_string(kMaxCoordinates));
  }
  if (body_count < 1 || body_count > kMaxBodies) {
    throw std::invalid_argument(name + ": body_count = " + std::to_string(body_count) +
                                ": expected 1 to " + std::to_string(kMaxBodies));
  }
  std::array<bool, kMaxCoordinates> moves{};
  for (int i = 0; i < body_count; ++i) {
    const Body& b = bodies[static_cast<std::size_t>(i)];
    const std::string what = name + ": " + body_label(*this, i);
    if (b.parent < -1 || b.parent >= i) {
      throw std::invalid_argument(what + ": parent " + std::to_string(b.parent) +
                                  " must be -1 (the base) or an earlier body");
    }
    const kin::DhJoint& j = b.joint;
    if (!std::isfinite(j.alpha_rad) || !std::isfinite(j.d_m) ||
        !std::isfinite(j.theta_offset_rad) || !std::isfinite(j.r_m)) {
      throw std::invalid_argument(what + ": joint parameters must be finite");
    }
    for (int k = 0; k < kMaxCoordinates; ++k) {
      const double c = b.coupling[static_cast<std::size_t>(k)];
      if (!std::isfinite(c) || (k >= coordinate_count && c != 0.0)) {
        throw std::invalid_argument(what + ": coupling[" + std::to_string(k) +
                                    "] must be finite and 0 beyond the coordinates");
      }
      if (c != 0.0) moves[static_cast<std::size_t>(k)] = true;
    }
    b.inertia.validate(what);
  }
  for (int k = 0; k < coordinate_count; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    if (!moves[uk]) {
      throw std::invalid_argument(name + ": coordinate " + std::to_string(k) + " (" +
                                  coordinate_names[uk] + ") moves no body");
    }
    if (!std::isfinite(free_damping_nms_rad[uk]) || free_damping_nms_rad[uk] < 0.0) {
      throw std::invalid_argument(name + ": free_damping_nms_rad[" + std::to_string(k) +
                                  "] must be finite and >= 0");
    }
  }
  if (tool_body < -1 || tool_body >= body_count) {
    throw std::invalid_argument(name + ": tool_body " + std::to_string(tool_body) +
                                " is not a body");
  }
  if (!X_body_tool.matrix().allFinite()) {
    throw std::invalid_argument(name + ": the tool transform must be finite");
  }
  if (total_mass_kg() <= 0.0) throw std::invalid_argument(name + ": the bodies have no mass");
}

int Multibody::free_count() const noexcept {
  int count = 0;
  for (int k = 0; k < coordinate_count; ++k) count += free[static_cast<std::size_t>(k)] ? 1 : 0;
  return count;
}

double Multibody::total_mass_kg() const noexcept {
  double mass = 0.0;
  for (int i = 0; i < body_count; ++i) mass += bodies[static_cast<std::size_t>(i)].inertia.mass_kg;
  return mass;
}

Coordinates rnea(const Multibody& m, const Coordinates& q, const Coordinates& qd,
                 const Coordinates& qdd, const BaseMotion& base) noexcept {
  const JointFrames f = joint_frames(m, q);
  PassInput in;
  set_rates(m, qd, qdd, in);
  in.omega0 = base.omega_rad_s;
  in.omega_dot0 = base.omega_dot_rad_s2;
  in.accel0 = base.origin_accel_m_s2 - base.gravity_m_s2;
  return newton_euler<true>(m, f, in);
}

DynamicsSplit split(const Multibody& m, const Coordinates& q, const Coordinates& qd,
                    const BaseMotion& base) noexcept {
  const int n = m.coordinate_count;
  const JointFrames f = joint_frames(m, q);
  DynamicsSplit s;
  s.M.resize(n, n);
  for (int j = 0; j < n; ++j) s.M.col(j) = mass_column(m, f, j);
  PassInput v;
  set_rates(m, qd, Coordinates::Zero(n), v);
  v.omega0 = base.omega_rad_s;
  s.V = newton_euler<true>(m, f, v);
  PassInput g;
  g.accel0 = base.origin_accel_m_s2 - base.gravity_m_s2;
  s.G = newton_euler<false>(m, f, g);
  PassInput b;
  b.omega_dot0 = base.omega_dot_rad_s2;
  s.B = newton_euler<false>(m, f, b);
  return s;
}

BodyPoses body_poses(const Multibody& m, const Coordinates& q) noexcept {
  BodyPoses poses;
  for (int i = 0; i < m.body_count; ++i) {
    const Body& b = m.bodies[static_cast<std::size_t>(i)];
    const Eigen::Isometry3d X = kin::dh_transform(b.joint, joint_variable(b, q, m.coordinate_count));
    poses.X_0b[static_cast<std::size_t>(i)] =
        b.parent < 0 ? X : poses.X_0b[static_cast<std::size_t>(b.parent)] * X;
  }
  if (m.tool_body >= 0) {
    poses.X_0tool = poses.X_0b[static_cast<std::size_t>(m.tool_body)] * m.X_body_tool;
  }
  return poses;
}

double kinetic_energy(const Multibody& m, const Coordinates& q, const Coordinates& qd) noexcept {
  // From the bodies' velocities (a recursion of its own, not through M).
  const JointFrames f = joint_frames(m, q);
  std::array<Vector3d, kMaxBodies> w, v;
  double energy = 0.0;
  for (int i = 0; i < m.body_count; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Body& b = m.bodies[ui];
    const Vector3d wp = b.parent < 0 ? Vector3d::Zero() : w[static_cast<std::size_t>(b.parent)];
    const Vector3d vp = b.parent < 0 ? Vector3d::Zero() : v[static_cast<std::size_t>(b.parent)];
    w[ui] = f.R[ui].transpose() * wp +
            joint_variable(b, qd, m.coordinate_count) * Vector3d::UnitZ();
    v[ui] = f.R[ui].transpose() * (vp + wp.cross(f.t[ui]));
    const Vector3d v_com = v[ui] + w[ui].cross(b.inertia.com_m);
    energy += 0.5 * b.inertia.mass_kg * v_com.squaredNorm() +
              0.5 * w[ui].dot(b.inertia.inertia_com_kgm2 * w[ui]);
  }
  return energy;
}

double potential_energy(const Multibody& m, const Coordinates& q,
                        const Vector3d& gravity_m_s2) noexcept {
  const BodyPoses poses = body_poses(m, q);
  double energy = 0.0;
  for (int i = 0; i < m.body_count; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const kin::BodyInertia& I = m.bodies[ui].inertia;
    energy -= I.mass_kg * gravity_m_s2.dot(poses.X_0b[ui] * I.com_m);
  }
  return energy;
}

Vector3d centre_of_mass(const Multibody& m, const Coordinates& q) noexcept {
  const BodyPoses poses = body_poses(m, q);
  Vector3d moment = Vector3d::Zero();
  double mass = 0.0;
  for (int i = 0; i < m.body_count; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const kin::BodyInertia& I = m.bodies[ui].inertia;
    moment += I.mass_kg * (poses.X_0b[ui] * I.com_m);
    mass += I.mass_kg;
  }
  return mass > 0.0 ? Vector3d(moment / mass) : Vector3d::Zero();
}

Coordinates forward_dynamics(const Multibody& m, const Coordinates& q, const Coordinates& qd,
                             const Coordinates& tau, const BaseMotion& base) noexcept {
  const DynamicsSplit s = split(m, q, qd, base);
  const Eigen::LDLT<MassMatrix> ldlt(s.M);
  return ldlt.solve(tau - s.V - s.G - s.B);
}

Coordinates free_accelerations(const Multibody& m, const Coordinates& q, const Coordinates& qd,
                               const Coordinates& qdd, const BaseMotion& base) noexcept {
  const int n = m.coordinate_count;
  std::array<int, kMaxCoordinates> index{};
  int nf = 0;
  Coordinates driven = qdd;
  for (int k = 0; k < n; ++k) {
    if (m.free[static_cast<std::size_t>(k)]) {
      index[static_cast<std::size_t>(nf++)] = k;
      driven[k] = 0.0;
    }
  }
  if (nf == 0) return qdd;
  // The torque the free joints would need to stay unaccelerated, then M_ff.
  const Coordinates bias = rnea(m, q, qd, driven, base);
  const JointFrames f = joint_frames(m, q);
  MassMatrix M_ff(nf, nf);
  Coordinates rhs(nf);
  for (int c = 0; c < nf; ++c) {
    const Coordinates column = mass_column(m, f, index[static_cast<std::size_t>(c)]);
    for (int r = 0; r < nf; ++r) M_ff(r, c) = column[index[static_cast<std::size_t>(r)]];
    const int k = index[static_cast<std::size_t>(c)];
    rhs[c] = -m.free_damping_nms_rad[static_cast<std::size_t>(k)] * qd[k] - bias[k];
  }
  Coordinates out = qdd;
  if (nf == 1) {
    out[index[0]] = rhs[0] / M_ff(0, 0);
    return out;
  }
  const Coordinates x = Eigen::LDLT<MassMatrix>(M_ff).solve(rhs);
  for (int c = 0; c < nf; ++c) out[index[static_cast<std::size_t>(c)]] = x[c];
  return out;
}

}  // namespace mla::dyn
