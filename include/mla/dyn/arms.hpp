// Multibody models of the arms from their arm files (inertial data: docs/dyn.md), and the
// bridges between the dynamics and the rest of the project: the loading arm's readings, the
// Style 80 inclinometer and the FLNG motion of mla::sea.
//
// Coordinates of a loading arm's dynamics (thesis Table 1.1): the readings phi, alpha, beta,
// gamma of the actuated joints, and the Style 80's angle theta_deck from the downward deck
// normal in the arm plane, positive in the sense of alpha and beta (its angle relative to the
// deck, not to gravity; theta_deck = theta on a level deck). They map linearly onto the DH model
// (Table 2.6): q1 = phi, q2 = -alpha, q3 = alpha - beta, q4 = beta - theta_deck, q5 = gamma. The
// generalized forces are therefore the actuators' own: the slew torque, the inboard cylinder's
// torque about the inboard joint (alpha, link 2 against link 1), the outboard cylinder's torque
// (beta, the crank against link 1), the torque holding the Style 80 (0 when it swings freely),
// and the swivel torque.
#pragma once

#include "mla/dyn/multibody.hpp"
#include "mla/kin/loading_arm.hpp"
#include "mla/kin/serial_arm.hpp"
#include "mla/sea/pose.hpp"

namespace mla::dyn {

// The coordinates of a loading arm, in this order (indices into Coordinates).
enum LoadingArmCoordinate : int { kPhi = 0, kAlpha = 1, kBeta = 2, kThetaDeck = 3, kGamma = 4 };
inline constexpr int kLoadingArmCoordinates = 5;

// The model of a loading arm: links 1-5, the inboard counterweight on link 2, the crank with the
// outboard counterweight and the rod; theta_deck is free. Throws std::invalid_argument naming
// the arm file when it holds no inertial data.
[[nodiscard]] Multibody loading_arm_multibody(const kin::ArmModel& arm);
// The model of a serial robot: one body per DH row, every coordinate driven (q are the DH joint
// variables). Throws std::invalid_argument naming the arm file when it holds no `links:`.
[[nodiscard]] Multibody serial_multibody(const kin::SerialArmModel& arm);

// Readings (with theta the inclinometer's angle from the gravity equilibrium) to coordinates and
// back, for the FLNG attitude: theta = theta_deck + s_eq(phi, attitude) (Table 2.6).
[[nodiscard]] Coordinates coordinates_from_readings(const kin::JointReadings& readings,
                                                    const kin::FlngAttitude& attitude) noexcept;
[[nodiscard]] kin::JointReadings readings_from_coordinates(
    const Coordinates& coordinates, const kin::FlngAttitude& attitude) noexcept;

// The base motion of R_0 from the arm foot's motion in the earth-fixed frame R_r (mla::sea,
// FrameMotion of r_P_0: rotation R_r0, omega and alpha in R_r): everything rotated into R_0,
// gravity -g z_r.
[[nodiscard]] BaseMotion base_motion_from_arm_foot(const sea::FrameMotion& arm_foot,
                                                   double gravity_m_s2 = 9.81) noexcept;

// Small-oscillation period [s] of the Style 80 about its gravity equilibrium, the other joints
// held at `coordinates` on a level deck: T = 2 pi sqrt(M_44 / dG_4/dtheta) from the dynamics, at
// the equilibrium angle (found by Newton's method on G_4).
[[nodiscard]] double style80_period_s(const Multibody& arm, const Coordinates& coordinates,
                                      double gravity_m_s2 = 9.81) noexcept;

}  // namespace mla::dyn
