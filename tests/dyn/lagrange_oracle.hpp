// An independent reference for the dynamics: Lagrange's equations of the tree of bodies in the
// earth-fixed frame, differentiated exactly by forward-mode automatic differentiation.
//
// Nothing here calls the module's kinematics or Newton-Euler code: the body poses come from the
// Multibody's data (parents, modified-DH parameters, couplings, inertias) through a templated DH
// transform of its own, with the base R_0 moving as
//   R(t) = R0 exp([phi(t)]x), phi(t) = omega0 t + 1/2 omegadot0 t^2   (body-frame rates, in R_0),
//   p(t) = p0 + v0 t + 1/2 a t^2                                        (earth frame),
// and gravity g constant in the earth frame. Then
//   L(q, qd, t) = sum_b 1/2 m_b |v_Gb|^2 + 1/2 w_b' I_b w_b + m_b g . p_Gb,
//   tau_k = d/dt dL/dqd_k - dL/dq_k at t = 0.
// Velocities are the tangents of the poses along (q + qd eps, t + eps); d/dt dL/dqd_k is the mixed
// second derivative of L along the path q(t) = q + qd t, qd(t) = qd + qdd t. The truncated
// exponential series (order 8) is exact for the derivatives up to order 2 at t = 0 that the
// equations need (phi(0) = 0).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "mla/dyn/multibody.hpp"

namespace mla::dyn::test {

// A forward-mode dual number x = v + d eps (eps^2 = 0); nest it for higher derivatives.
template <class T>
struct Dual {
  T v{};
  T d{};
  Dual() = default;
  Dual(double x) : v(x), d(0.0) {}  // NOLINT: constants promote implicitly
  Dual(const T& value, const T& derivative) : v(value), d(derivative) {}
};

template <class T>
Dual<T> operator+(const Dual<T>& a, const Dual<T>& b) {
  return {a.v + b.v, a.d + b.d};
}
template <class T>
Dual<T> operator-(const Dual<T>& a, const Dual<T>& b) {
  return {a.v - b.v, a.d - b.d};
}
template <class T>
Dual<T> operator-(const Dual<T>& a) {
  return {-a.v, -a.d};
}
template <class T>
Dual<T> operator*(const Dual<T>& a, const Dual<T>& b) {
  return {a.v * b.v, a.v * b.d + a.d * b.v};
}
template <class T>
Dual<T> operator*(double s, const Dual<T>& a) {
  return {s * a.v, s * a.d};
}
template <class T>
Dual<T> operator*(const Dual<T>& a, double s) {
  return {s * a.v, s * a.d};
}
template <class T>
Dual<T> operator+(const Dual<T>& a, double s) {
  return {a.v + s, a.d};
}
template <class T>
Dual<T> operator+(double s, const Dual<T>& a) {
  return {a.v + s, a.d};
}
template <class T>
Dual<T>& operator+=(Dual<T>& a, const Dual<T>& b) {
  return a = a + b;
}

template <class T>
Dual<T> sin(const Dual<T>& x);
template <class T>
Dual<T> cos(const Dual<T>& x);
template <class T>
Dual<T> sin(const Dual<T>& x) {
  using std::cos;
  using std::sin;
  return {sin(x.v), cos(x.v) * x.d};
}
template <class T>
Dual<T> cos(const Dual<T>& x) {
  using std::cos;
  using std::sin;
  return {cos(x.v), -(sin(x.v) * x.d)};
}

template <class S>
using Vec3 = std::array<S, 3>;
template <class S>
using Mat3 = std::array<std::array<S, 3>, 3>;  // [row][column]

template <class S>
Mat3<S> mat(const Eigen::Matrix3d& M) {
  Mat3<S> out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[r][c] = S(M(r, c));
  return out;
}
template <class S>
Vec3<S> vec(const Eigen::Vector3d& v) {
  return {S(v.x()), S(v.y()), S(v.z())};
}
template <class S>
Mat3<S> identity() {
  Mat3<S> I;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) I[r][c] = S(r == c ? 1.0 : 0.0);
  return I;
}
template <class S>
Mat3<S> operator*(const Mat3<S>& A, const Mat3<S>& B) {
  Mat3<S> C;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) C[r][c] = A[r][0] * B[0][c] + A[r][1] * B[1][c] + A[r][2] * B[2][c];
  return C;
}
template <class S>
Vec3<S> operator*(const Mat3<S>& A, const Vec3<S>& x) {
  Vec3<S> y;
  for (int r = 0; r < 3; ++r) y[r] = A[r][0] * x[0] + A[r][1] * x[1] + A[r][2] * x[2];
  return y;
}
template <class S>
Mat3<S> transpose(const Mat3<S>& A) {
  Mat3<S> B;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) B[r][c] = A[c][r];
  return B;
}
template <class S>
Vec3<S> operator+(const Vec3<S>& a, const Vec3<S>& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
template <class S>
Vec3<S> scale(double s, const Vec3<S>& a) {
  return {s * a[0], s * a[1], s * a[2]};
}
template <class S>
Vec3<S> scale(const S& s, const Vec3<S>& a) {
  return {s * a[0], s * a[1], s * a[2]};
}
template <class S>
S dot(const Vec3<S>& a, const Vec3<S>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// X = Rx(alpha) Tx(d) Rz(theta) Tz(r), written out: R = Rx(alpha) Rz(theta), p = d x + r R z.
template <class S>
void dh(const kin::DhJoint& j, const S& theta, Mat3<S>& R, Vec3<S>& p) {
  using std::cos;
  using std::sin;
  const double ca = std::cos(j.alpha_rad), sa = std::sin(j.alpha_rad);
  const S ct = cos(theta), st = sin(theta);
  R = {{{ct, -st, S(0.0)}, {ca * st, ca * ct, S(-sa)}, {sa * st, sa * ct, S(ca)}}};
  p = {S(j.d_m) + j.r_m * R[0][2], j.r_m * R[1][2], j.r_m * R[2][2]};
}

// Poses of every body frame in R_0 (rotation and origin) for the coordinates q.
template <class S>
void tree_poses(const Multibody& m, const std::array<S, kMaxCoordinates>& q,
                std::array<Mat3<S>, kMaxBodies>& R0b, std::array<Vec3<S>, kMaxBodies>& p0b) {
  for (int i = 0; i < m.body_count; ++i) {
    const Body& b = m.bodies[static_cast<std::size_t>(i)];
    S s(b.joint.theta_offset_rad);
    for (int k = 0; k < m.coordinate_count; ++k) {
      s = s + b.coupling[static_cast<std::size_t>(k)] * q[static_cast<std::size_t>(k)];
    }
    Mat3<S> R;
    Vec3<S> p;
    dh(b.joint, s, R, p);
    if (b.parent < 0) {
      R0b[static_cast<std::size_t>(i)] = R;
      p0b[static_cast<std::size_t>(i)] = p;
    } else {
      const auto up = static_cast<std::size_t>(b.parent);
      R0b[static_cast<std::size_t>(i)] = R0b[up] * R;
      p0b[static_cast<std::size_t>(i)] = p0b[up] + R0b[up] * p;
    }
  }
}

// The base's motion in the earth frame (the parameters of R(t) and p(t) above).
struct EarthBase {
  Eigen::Matrix3d R0 = Eigen::Matrix3d::Identity();      // R_earth,0 at t = 0
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();          // earth frame [m]
  Eigen::Vector3d v0 = Eigen::Vector3d::Zero();          // earth frame [m/s]
  Eigen::Vector3d a = Eigen::Vector3d::Zero();           // earth frame [m/s^2]
  Eigen::Vector3d omega0 = Eigen::Vector3d::Zero();      // in R_0 [rad/s]
  Eigen::Vector3d omega_dot0 = Eigen::Vector3d::Zero();  // in R_0 [rad/s^2]
  Eigen::Vector3d g = Eigen::Vector3d(0.0, 0.0, -9.81);  // earth frame [m/s^2]
  // Instead of R0 exp([phi(t)]x) and p(t): a vessel's path in ZYX angles, R(t) = Rz(yaw(t))
  // Ry(pitch(t)) Rx(roll(t)), each angle quadratic in t, with R_0 at `offset` (vessel axes) from
  // the vessel's origin p(t): p_0(t) = p(t) + R(t) offset (the time path the sea module models).
  struct Zyx {
    bool enabled = false;
    Eigen::Vector3d angles = Eigen::Vector3d::Zero();  // roll, pitch, yaw at t = 0 [rad]
    Eigen::Vector3d rates = Eigen::Vector3d::Zero();   // their first derivatives [rad/s]
    Eigen::Vector3d accels = Eigen::Vector3d::Zero();  // their second derivatives [rad/s^2]
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // [m]
  } zyx;

  // The same motion as the module's BaseMotion (everything in R_0 at t = 0).
  [[nodiscard]] BaseMotion base_motion() const {
    BaseMotion b;
    b.omega_rad_s = omega0;
    b.omega_dot_rad_s2 = omega_dot0;
    b.origin_accel_m_s2 = R0.transpose() * a;
    b.gravity_m_s2 = R0.transpose() * g;
    return b;
  }
};

// L(q, qd, t) for any scalar T (itself a dual number when differentiated).
template <class T>
T lagrangian(const Multibody& m, const EarthBase& base, const std::array<T, kMaxCoordinates>& q,
             const std::array<T, kMaxCoordinates>& qd, const T& t) {
  using S = Dual<T>;  // the velocity tangent: (q + qd eps, t + eps)
  std::array<S, kMaxCoordinates> qs{};
  for (int k = 0; k < m.coordinate_count; ++k) {
    qs[static_cast<std::size_t>(k)] =
        S(q[static_cast<std::size_t>(k)], qd[static_cast<std::size_t>(k)]);
  }
  const S ts(t, T(1.0));
  // R(t) = R0 exp([phi]x), by its series.
  Vec3<S> phi;
  for (int r = 0; r < 3; ++r) phi[r] = base.omega0[r] * ts + (0.5 * base.omega_dot0[r]) * (ts * ts);
  Mat3<S> A = {{{S(0.0), -phi[2], phi[1]}, {phi[2], S(0.0), -phi[0]}, {-phi[1], phi[0], S(0.0)}}};
  Mat3<S> E = identity<S>(), term = identity<S>();
  for (int k = 1; k <= 8; ++k) {
    term = term * A;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) term[r][c] = (1.0 / k) * term[r][c];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) E[r][c] = E[r][c] + term[r][c];
  }
  Mat3<S> Rb = mat<S>(base.R0) * E;
  Vec3<S> pb;
  for (int r = 0; r < 3; ++r) pb[r] = base.p0[r] + base.v0[r] * ts + (0.5 * base.a[r]) * (ts * ts);
  if (base.zyx.enabled) {
    using std::cos;
    using std::sin;
    Vec3<S> ang;
    for (int r = 0; r < 3; ++r) {
      ang[r] = base.zyx.angles[r] + base.zyx.rates[r] * ts + (0.5 * base.zyx.accels[r]) * (ts * ts);
    }
    const S cr = cos(ang[0]), sr = sin(ang[0]), cp = cos(ang[1]), sp = sin(ang[1]),
            cy = cos(ang[2]), sy = sin(ang[2]);
    const S o(0.0), l(1.0);
    const Mat3<S> Rx = {{{l, o, o}, {o, cr, -sr}, {o, sr, cr}}};
    const Mat3<S> Ry = {{{cp, o, sp}, {o, l, o}, {-sp, o, cp}}};
    const Mat3<S> Rz = {{{cy, -sy, o}, {sy, cy, o}, {o, o, l}}};
    Rb = Rz * Ry * Rx;
    pb = pb + Rb * vec<S>(base.zyx.offset);
  }

  std::array<Mat3<S>, kMaxBodies> R0b;
  std::array<Vec3<S>, kMaxBodies> p0b;
  tree_poses(m, qs, R0b, p0b);
  T L(0.0);
  for (int i = 0; i < m.body_count; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const kin::BodyInertia& I = m.bodies[ui].inertia;
    const Mat3<S> Rw = Rb * R0b[ui];
    const Vec3<S> pG = pb + Rb * (p0b[ui] + R0b[ui] * vec<S>(I.com_m));
    T kinetic(0.0), potential(0.0);
    for (int r = 0; r < 3; ++r) {
      kinetic = kinetic + (0.5 * I.mass_kg) * (pG[r].d * pG[r].d);
      potential = potential + (-I.mass_kg * base.g[r]) * pG[r].v;
    }
    // w_b from [w_b]x = Rw' dRw/dt, in the body frame.
    Mat3<T> Rv, Rd;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        Rv[r][c] = Rw[r][c].v;
        Rd[r][c] = Rw[r][c].d;
      }
    const Mat3<T> W = transpose(Rv) * Rd;
    const Vec3<T> w = {W[2][1], W[0][2], W[1][0]};
    const Vec3<T> Iw = mat<T>(I.inertia_com_kgm2) * w;
    kinetic = kinetic + 0.5 * dot(w, Iw);
    L = L + kinetic - potential;
  }
  return L;
}

// tau_k = d/dt dL/dqd_k - dL/dq_k at t = 0, for the state (q, qd, qdd).
inline Coordinates lagrange_tau(const Multibody& m, const EarthBase& base, const Coordinates& q,
                                const Coordinates& qd, const Coordinates& qdd) {
  using D1 = Dual<double>;
  using D2 = Dual<D1>;
  const int n = m.coordinate_count;
  Coordinates tau(n);
  for (int k = 0; k < n; ++k) {
    // dL/dq_k.
    std::array<D1, kMaxCoordinates> q1{}, qd1{};
    for (int j = 0; j < n; ++j) {
      q1[static_cast<std::size_t>(j)] = D1(q[j], j == k ? 1.0 : 0.0);
      qd1[static_cast<std::size_t>(j)] = D1(qd[j], 0.0);
    }
    const double dL_dq = lagrangian(m, base, q1, qd1, D1(0.0)).d;
    // d/dt dL/dqd_k: inner eps1 along qd_k, outer eps2 along the path in time.
    std::array<D2, kMaxCoordinates> q2{}, qd2{};
    for (int j = 0; j < n; ++j) {
      q2[static_cast<std::size_t>(j)] = D2(D1(q[j], 0.0), D1(qd[j], 0.0));
      qd2[static_cast<std::size_t>(j)] = D2(D1(qd[j], j == k ? 1.0 : 0.0), D1(qdd[j], 0.0));
    }
    const D2 L = lagrangian(m, base, q2, qd2, D2(D1(0.0), D1(1.0)));
    tau[k] = L.d.d - dL_dq;
  }
  return tau;
}

// The potential energy's gradient dU/dq (U = -sum m g0 . p_G, g0 in R_0), and U, by AD of the
// same kinematics: the gravity term of the generalized forces on a base at rest.
inline Coordinates gravity_gradient(const Multibody& m, const Coordinates& q,
                                    const Eigen::Vector3d& g0, double* U = nullptr) {
  using D1 = Dual<double>;
  const int n = m.coordinate_count;
  Coordinates G(n);
  for (int k = 0; k < n; ++k) {
    std::array<D1, kMaxCoordinates> q1{};
    for (int j = 0; j < n; ++j) q1[static_cast<std::size_t>(j)] = D1(q[j], j == k ? 1.0 : 0.0);
    std::array<Mat3<D1>, kMaxBodies> R0b;
    std::array<Vec3<D1>, kMaxBodies> p0b;
    tree_poses(m, q1, R0b, p0b);
    D1 u(0.0);
    for (int i = 0; i < m.body_count; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const kin::BodyInertia& I = m.bodies[ui].inertia;
      const Vec3<D1> pG = p0b[ui] + R0b[ui] * vec<D1>(I.com_m);
      for (int r = 0; r < 3; ++r) u = u + (-I.mass_kg * g0[r]) * pG[r];
    }
    G[k] = u.d;
    if (U != nullptr) *U = u.v;
  }
  return G;
}

// Centre of mass [m] in R_0 and total mass, from the same kinematics.
inline Eigen::Vector3d tree_com(const Multibody& m, const Coordinates& q, double* mass = nullptr) {
  std::array<double, kMaxCoordinates> qa{};
  for (int k = 0; k < m.coordinate_count; ++k) qa[static_cast<std::size_t>(k)] = q[k];
  std::array<Mat3<double>, kMaxBodies> R0b;
  std::array<Vec3<double>, kMaxBodies> p0b;
  tree_poses(m, qa, R0b, p0b);
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (int i = 0; i < m.body_count; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const kin::BodyInertia& I = m.bodies[ui].inertia;
    const Vec3<double> pG = p0b[ui] + R0b[ui] * vec<double>(I.com_m);
    moment += I.mass_kg * Eigen::Vector3d(pG[0], pG[1], pG[2]);
    total += I.mass_kg;
  }
  if (mass != nullptr) *mass = total;
  return moment / total;
}

}  // namespace mla::dyn::test
