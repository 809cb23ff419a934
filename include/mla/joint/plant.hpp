// The hydraulic joints phi, alpha, beta of a loading arm (thesis Sec. 3.2; parameters from the
// arm file's `hydraulics:` section, docs/joint.md). Per joint, from the valve command to the
// angle:
//   u in [-1, 1] (spool opening) -> transport delay -> steady-state gain K(u) [rad/s] with its
//   dead zone and offset (Fig. 3.10) -> load and supply: the load torque tau [N m] needs the
//   pressure p_L = tau / D (D = cylinder area x lever arm [m^3/rad], the piston's when pushing,
//   the annulus' when pulling) and the valve passes w K(u) sqrt(1 - sign(w) p_L / p_s) (0, a
//   stall, when the load needs the whole supply pressure p_s); the pump's capacity Q_max
//   scales every joint's flow down when their sum D |w| exceeds it -> valve and flow dynamics
//   (first order, or second order with a damping ratio) with the -3 dB bandwidth of Table 3.3
//   -> the joint velocity v -> the angle q.
// On top of the joint, the structure's first mode (Table 3.1) as a lightly damped oscillator
// between the joint and the coupler, driven by the joint's acceleration: x'' + 2 zeta_m w_m x'
// + w_m^2 x = -dv/dt; x [rad] is the coupler's deflection as an angle about the joint axis.
// The encoders read q + noise, quantized (core::Random: the run is reproducible by its seed).
//
// The plant advances in fixed steps of kPlantStepS (RK4 on the linear dynamics, the input held
// over a step); the delay lines are fixed-size rings. reset(), step() and read_encoders() are
// allocation-free and noexcept.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "mla/core/random.hpp"
#include "mla/kin/hydraulics.hpp"

namespace mla::joint {

inline constexpr int kJoints = kin::kHydraulicJoints;  // phi, alpha, beta
inline constexpr double kPlantStepS = 1e-3;
inline constexpr std::size_t kMaxDelaySteps = 2048;     // a transport delay of 2.048 s at most
inline constexpr const char* kJointNames[kJoints] = {"phi", "alpha", "beta"};

using JointArray = std::array<double, kJoints>;

// The 2 % lag [s] of the valve dynamics' unit step response (without transport delay): the
// time the velocity takes to reach 2 % of its final value.
[[nodiscard]] double dynamics_lag_s(const kin::HydraulicJointSpec& spec);

// The parameters of one joint's plant derived from its spec. Throws std::invalid_argument
// naming `what` (e.g. "builtin:olaf: hydraulics.joints.phi") when the step-response delay is
// shorter than the dynamics' own lag or the transport delay exceeds the delay line.
struct JointPlantParameters {
  kin::HydraulicJointSpec spec;
  double transport_delay_s = 0.0;  // delay_s - dynamics_lag_s
  std::size_t delay_steps = 0;     // round(transport_delay_s / kPlantStepS)
  double omega_n_rad_s = 0.0;      // order 2: natural frequency giving the bandwidth
  double tau_s = 0.0;              // order 1: time constant 1 / (2 pi bandwidth)
  double displacement_push_m3_rad = 0.0;  // piston area x lever arm
  double displacement_pull_m3_rad = 0.0;  // annulus area x lever arm
  double mode_omega_rad_s = 0.0;
};
[[nodiscard]] JointPlantParameters plant_parameters(const kin::HydraulicJointSpec& spec,
                                                    const std::string& what);

struct JointState {
  double q_rad = 0.0;
  double v_rad_s = 0.0;
  double a_rad_s2 = 0.0;             // dv/dt
  double deflection_rad = 0.0;       // the mode's coordinate x
  double deflection_rate_rad_s = 0.0;
  double load_pressure_pa = 0.0;     // p_L of the last step (signed: pushing > 0)
  double flow_m3_s = 0.0;            // D |w| after the supply's limits
  double valve_u = 0.0;              // the command leaving the delay line
  bool stalled = false;              // the valve is open but the load needs all of p_s
  bool pump_saturated = false;       // the pump limited the flows in the last step
};

class Plant {
 public:
  // Throws std::invalid_argument naming `source` and the joint (plant_parameters).
  Plant(const kin::ArmHydraulics& hydraulics, std::uint64_t seed, const std::string& source);

  // Every joint at rest at q (delay lines full of u = 0: inside the dead zones).
  void reset(const JointArray& q_rad) noexcept;
  // Every joint moved to q [rad] by an outside constraint (the coupler clamped to the
  // manifold), its velocity, valve and delay-line state kept: the drive's flow goes on as it
  // was, so that the joints carry on from there once the constraint lets go.
  void place(const JointArray& q_rad) noexcept;
  // Advances dt_s (a whole number of plant steps, relative 1e-9; false and nothing done
  // otherwise) with the valve commands u (clamped to [-1, 1]; NaN is taken as 0) and the load
  // torques tau [N m] (what the actuators must provide) held.
  [[nodiscard]] bool step(const JointArray& u, const JointArray& load_nm, double dt_s) noexcept;
  // The encoders: q + N(0, noise), quantized to the resolution [rad].
  [[nodiscard]] JointArray read_encoders() noexcept;

  [[nodiscard]] const JointState& state(int j) const noexcept {
    return state_[static_cast<std::size_t>(j)];
  }
  [[nodiscard]] const JointPlantParameters& parameters(int j) const noexcept {
    return params_[static_cast<std::size_t>(j)];
  }
  [[nodiscard]] const kin::ArmHydraulics& hydraulics() const noexcept { return hydraulics_; }
  // Steps, since construction, in which a joint stalled or the pump saturated.
  [[nodiscard]] long stall_steps() const noexcept { return stall_steps_; }
  [[nodiscard]] long pump_saturated_steps() const noexcept { return pump_steps_; }

 private:
  void substep(const JointArray& load_nm) noexcept;

  kin::ArmHydraulics hydraulics_;
  std::array<JointPlantParameters, kJoints> params_{};
  std::array<JointState, kJoints> state_{};
  std::array<std::array<double, kMaxDelaySteps + 1>, kJoints> delay_{};
  std::size_t head_ = 0;
  JointArray u_in_{};
  core::Random random_;
  long stall_steps_ = 0, pump_steps_ = 0;
};

}  // namespace mla::joint
