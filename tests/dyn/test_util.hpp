// Helpers shared by the dynamics tests: the MLA_TEST_SCALE knob, random rigid bodies, random
// serial chains and random trees of bodies (from the project's seeded random numbers), and random
// states and base motions.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "../test_scale.hpp"
#include "mla/core/random.hpp"
#include "mla/dyn/arms.hpp"
#include "mla/dyn/multibody.hpp"
#include "mla/kin/arm_file.hpp"

namespace mla::dyn::test {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;

// Case counts are multiplied by MLA_TEST_SCALE (default 1).
inline int scaled(int n) { return static_cast<int>(n * mla::test::scale()); }

inline Eigen::Vector3d random_unit_vector(core::Random& rng) {
  Eigen::Vector3d v;
  do {
    for (int k = 0; k < 3; ++k) v[k] = rng.normal();
  } while (v.norm() < 1e-6);
  return v.normalized();
}

inline Eigen::Vector3d random_vector(core::Random& rng, double magnitude) {
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) v[k] = rng.uniform(-magnitude, magnitude);
  return v;
}

inline Eigen::Matrix3d random_rotation(core::Random& rng) {
  const double angle = rng.uniform(0.0, kPi);
  return Eigen::AngleAxisd(angle, random_unit_vector(rng)).toRotationMatrix();
}

// A physical rigid body: principal moments from three non-negative second moments of a mass
// distribution (I1 = s_y + s_z, ...: the triangle inequality by construction), in random axes.
inline kin::BodyInertia random_body(core::Random& rng, double mass_max_kg = 10.0,
                                    double size_m = 0.5) {
  kin::BodyInertia b;
  b.mass_kg = rng.uniform(0.1, mass_max_kg);
  b.com_m = random_vector(rng, size_m);
  Eigen::Vector3d s;
  for (int k = 0; k < 3; ++k) s[k] = b.mass_kg * size_m * size_m * rng.uniform(0.01, 0.3);
  const Eigen::Vector3d principal(s[1] + s[2], s[0] + s[2], s[0] + s[1]);
  const Eigen::Matrix3d R = random_rotation(rng);
  const Eigen::Matrix3d I = R * principal.asDiagonal() * R.transpose();
  b.inertia_com_kgm2 = 0.5 * (I + I.transpose());
  return b;
}

inline kin::DhJoint random_dh_joint(core::Random& rng) {
  return {rng.uniform(-kPi, kPi), rng.uniform(-1.0, 1.0), rng.uniform(-kPi, kPi),
          rng.uniform(-1.0, 1.0)};
}

// A random serial robot of `joints` joints (as an arm file would describe it), and its model.
inline kin::SerialArmModel random_serial_arm(core::Random& rng, int joints) {
  kin::SerialArmModel arm;
  arm.name = "random";
  arm.source = "random-serial";
  arm.chain.joint_count = joints;
  std::array<kin::BodyInertia, kin::kMaxDhJoints> links{};
  for (int j = 0; j < joints; ++j) {
    arm.chain.joints[static_cast<std::size_t>(j)] = random_dh_joint(rng);
    links[static_cast<std::size_t>(j)] = random_body(rng);
    arm.joints[static_cast<std::size_t>(j)].name = std::string("j").append(std::to_string(j + 1));
  }
  arm.links = links;
  return arm;
}

// A random tree of bodies: random parents, joints, couplings (some bodies fixed to their parent,
// some driven by combinations of several coordinates), point masses and massless bodies.
inline Multibody random_tree(core::Random& rng, int coordinates, int bodies) {
  Multibody m;
  m.name = "random-tree";
  m.coordinate_count = coordinates;
  m.body_count = bodies;
  for (int i = 0; i < bodies; ++i) {
    Body& b = m.bodies[static_cast<std::size_t>(i)];
    b.name = std::string("b").append(std::to_string(i));
    b.parent = static_cast<int>(rng.integer(-1, i - 1));
    b.joint = random_dh_joint(rng);
    if (!rng.bernoulli(0.15)) {
      for (int k = 0; k < coordinates; ++k) {
        if (rng.bernoulli(0.4)) b.coupling[static_cast<std::size_t>(k)] = rng.uniform(-2.0, 2.0);
      }
    }
    const double kind = rng.uniform();
    if (kind < 0.1) {
      b.inertia = kin::BodyInertia{};  // massless
    } else {
      b.inertia = random_body(rng);
      if (kind < 0.2) b.inertia.inertia_com_kgm2.setZero();  // a point mass
    }
  }
  for (int k = 0; k < coordinates; ++k) {
    bool moves = false;
    for (int i = 0; i < bodies; ++i) {
      moves = moves ||
              m.bodies[static_cast<std::size_t>(i)].coupling[static_cast<std::size_t>(k)] != 0.0;
    }
    if (!moves) {
      const auto i = static_cast<std::size_t>(rng.integer(0, bodies - 1));
      m.bodies[i].coupling[static_cast<std::size_t>(k)] = 1.0;
    }
  }
  m.bodies[0].inertia = random_body(rng);  // some mass
  m.validate();
  return m;
}

inline Coordinates random_coordinates(core::Random& rng, int n, double magnitude) {
  Coordinates x(n);
  for (int k = 0; k < n; ++k) x[k] = rng.uniform(-magnitude, magnitude);
  return x;
}

inline BaseMotion random_base(core::Random& rng) {
  BaseMotion b;
  b.omega_rad_s = random_vector(rng, 0.5);
  b.omega_dot_rad_s2 = random_vector(rng, 1.0);
  b.origin_accel_m_s2 = random_vector(rng, 3.0);
  b.gravity_m_s2 = 9.81 * random_unit_vector(rng);
  return b;
}

// The loading arms' and the iiwa's models from the built-in arm files.
inline Multibody arm_model(const std::string& name) {
  if (name == "iiwa") return serial_multibody(kin::load_builtin_serial_arm(name));
  return loading_arm_multibody(kin::load_builtin_loading_arm(name));
}

// Largest absolute entry of a vector (a torque scale), at least `floor`.
inline double inf_norm(const Coordinates& x, double floor = 0.0) {
  return std::max(floor, x.size() > 0 ? x.cwiseAbs().maxCoeff() : 0.0);
}

}  // namespace mla::dyn::test
