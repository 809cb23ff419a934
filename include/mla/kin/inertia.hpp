// Inertial data of the arms, as the arm files give them (`links:` and, for the loading arms, the
// counterweight parallelogram; format in docs/dyn.md). Plain data read by mla::kin's arm-file
// parser and turned into multibody models by mla::dyn.
//
// Units: kg, m, kg m^2. Every centre of mass and inertia tensor is expressed in the frame of the
// body that carries it (a DH link frame R_j, or the crank and rod frames defined below), the
// inertia taken about the centre of mass.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

namespace mla::kin {

struct BodyInertia {
  double mass_kg = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();
  // Inertia about the centre of mass, in the body frame's axes. The exact zero matrix declares a
  // point mass; anything else must be positive definite and satisfy the triangle inequality of
  // the principal moments (I1 + I2 >= I3 for every ordering).
  Eigen::Matrix3d inertia_com_kgm2 = Eigen::Matrix3d::Zero();

  // Throws std::invalid_argument naming `what` and the violated constraint: a negative or
  // non-finite mass, a non-finite centre of mass, an asymmetric, indefinite or non-physical
  // inertia tensor.
  void validate(const std::string& what) const;
  // Why the inertia tensor is not physical ("" when it is), e.g. "is not positive definite ...".
  [[nodiscard]] std::string inertia_problem() const;
  // The tensor [ixx, iyy, izz, ixy, ixz, iyz] of the arm files.
  [[nodiscard]] static Eigen::Matrix3d tensor(double ixx, double iyy, double izz, double ixy,
                                              double ixz, double iyz) noexcept;
};

// A loading arm's bodies (thesis Sec. 3.3.3, Fig. 3.17): the five links of its DH model and the
// counterweight parallelogram that drives the outboard link from the foot of the inboard link.
//  - links[j] is link j+1 in R_{j+1}: the slew turntable (R_1), the inboard link (R_2), the
//    outboard link with its short extension above the outboard joint (R_3), the Style 80 (R_4)
//    and the swivel with the coupler (R_5).
//  - The crank turns about the inboard joint's axis with the outboard link's orientation: its
//    frame R_k has the axes of R_3 and the origin of R_2. The outboard cylinder drives it
//    relative to link 1 (the reading beta).
//  - The rod joins the crank pin, at -crank_length_m x_k, to the outboard link's extension, at
//    -crank_length_m x_3 from the outboard joint: parallel to the inboard link, its frame R_l has
//    the axes of R_2 and its origin at the crank pin.
struct LoadingArmInertia {
  std::array<BodyInertia, 5> links{};
  BodyInertia inboard_counterweight;   // fixed to the inboard link, in R_2
  double crank_length_m = 0.0;         // crank radius = the outboard link's extension, > 0
  BodyInertia crank;                   // in R_k
  BodyInertia outboard_counterweight;  // fixed to the crank, in R_k
  BodyInertia rod;                     // in R_l
  // Viscous damping of the free Style 80 joint [N m s/rad] (bearing friction), >= 0.
  double style80_damping_nms_rad = 0.0;

  // Throws std::invalid_argument naming the body and the constraint.
  void validate() const;
};

}  // namespace mla::kin
