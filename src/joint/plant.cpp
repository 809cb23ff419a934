#include "mla/joint/plant.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mla/core/yaml_reader.hpp"

namespace mla::joint {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::size_t kRing = kMaxDelaySteps + 1;

// The natural frequency of a second-order low-pass whose gain is -3 dB at the bandwidth:
// |G(j r wn)|^2 = 1 / ((1 - r^2)^2 + (2 zeta r)^2) = 1/2 at r^2 = 1 - 2 zeta^2 +
// sqrt((1 - 2 zeta^2)^2 + 1).
double natural_frequency(double bandwidth_hz, double zeta) {
  const double b = 1.0 - 2.0 * zeta * zeta;
  const double r = std::sqrt(b + std::sqrt(b * b + 1.0));
  return kTwoPi * bandwidth_hz / r;
}

struct Derivs {
  double q, v, a, x, xd;
};

}  // namespace

double dynamics_lag_s(const kin::HydraulicJointSpec& spec) {
  if (spec.valve_order == 1) {
    const double tau = 1.0 / (kTwoPi * spec.bandwidth_hz);
    return -tau * std::log(1.0 - 0.02);
  }
  // The unit step response of wn^2 / (s^2 + 2 zeta wn s + wn^2), by RK4 with a fine step, to
  // the first crossing of 0.02 (interpolated).
  const double wn = natural_frequency(spec.bandwidth_hz, spec.damping_ratio);
  const double z = spec.damping_ratio;
  const double h = 1e-4 / wn;
  double y = 0.0, yd = 0.0, t = 0.0;
  const auto f = [&](double yy, double yyd) { return wn * wn * (1.0 - yy) - 2.0 * z * wn * yyd; };
  for (int i = 0; i < 10000000; ++i) {
    const double k1y = yd, k1v = f(y, yd);
    const double k2y = yd + 0.5 * h * k1v, k2v = f(y + 0.5 * h * k1y, yd + 0.5 * h * k1v);
    const double k3y = yd + 0.5 * h * k2v, k3v = f(y + 0.5 * h * k2y, yd + 0.5 * h * k2v);
    const double k4y = yd + h * k3v, k4v = f(y + h * k3y, yd + h * k3v);
    const double yn = y + h / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y);
    yd += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if (yn >= 0.02) return t + h * (0.02 - y) / (yn - y);
    y = yn;
    t += h;
  }
  return t;  // not reached for a low-pass of unit gain
}

JointPlantParameters plant_parameters(const kin::HydraulicJointSpec& spec,
                                      const std::string& what) {
  JointPlantParameters p;
  p.spec = spec;
  const double lag = dynamics_lag_s(spec);
  p.transport_delay_s = spec.delay_s - lag;
  if (p.transport_delay_s < -0.5 * kPlantStepS) {
    throw std::invalid_argument(
        what + ".delay_s: " + core::format_number(spec.delay_s) +
        " s is shorter than the valve dynamics' own 2 % lag " + core::format_number(lag) +
        " s (bandwidth " + core::format_number(spec.bandwidth_hz) + " Hz)");
  }
  p.transport_delay_s = std::max(0.0, p.transport_delay_s);
  p.delay_steps = static_cast<std::size_t>(std::lround(p.transport_delay_s / kPlantStepS));
  if (p.delay_steps > kMaxDelaySteps) {
    throw std::invalid_argument(what + ".delay_s: " + core::format_number(spec.delay_s) +
                                " s needs a transport delay longer than the delay line (" +
                                core::format_number(kMaxDelaySteps * kPlantStepS) + " s)");
  }
  if (spec.valve_order == 2) {
    p.omega_n_rad_s = natural_frequency(spec.bandwidth_hz, spec.damping_ratio);
  } else {
    p.tau_s = 1.0 / (kTwoPi * spec.bandwidth_hz);
  }
  const double piston = 0.25 * std::numbers::pi * spec.bore_m * spec.bore_m;
  const double rod = 0.25 * std::numbers::pi * spec.rod_m * spec.rod_m;
  p.displacement_push_m3_rad = piston * spec.lever_m;
  p.displacement_pull_m3_rad = (piston - rod) * spec.lever_m;
  p.mode_omega_rad_s = kTwoPi * spec.mode_hz;
  return p;
}

Plant::Plant(const kin::ArmHydraulics& hydraulics, std::uint64_t seed, const std::string& source)
    : hydraulics_(hydraulics), random_(seed) {
  for (int j = 0; j < kJoints; ++j) {
    params_[static_cast<std::size_t>(j)] =
        plant_parameters(hydraulics.joints[static_cast<std::size_t>(j)],
                         source + ": hydraulics.joints." + kJointNames[j]);
  }
  reset({0.0, 0.0, 0.0});
}

void Plant::reset(const JointArray& q_rad) noexcept {
  for (std::size_t j = 0; j < kJoints; ++j) {
    state_[j] = JointState{};
    state_[j].q_rad = q_rad[j];
    delay_[j].fill(0.0);
  }
  head_ = 0;
  u_in_ = {};
}

void Plant::place(const JointArray& q_rad) noexcept {
  for (std::size_t j = 0; j < kJoints; ++j) state_[j].q_rad = q_rad[j];
}

bool Plant::step(const JointArray& u, const JointArray& load_nm, double dt_s) noexcept {
  const double n = dt_s / kPlantStepS;
  const double steps = std::round(n);
  if (!(steps >= 1.0) || std::abs(n - steps) > 1e-9 * steps || steps > 1e9) return false;
  for (std::size_t j = 0; j < kJoints; ++j) {
    u_in_[j] = std::isnan(u[j]) ? 0.0 : std::clamp(u[j], -1.0, 1.0);
  }
  const auto count = static_cast<long>(steps);
  for (long i = 0; i < count; ++i) substep(load_nm);
  return true;
}

void Plant::substep(const JointArray& load_nm) noexcept {
  head_ = (head_ + 1) % kRing;
  JointArray w{};
  double flow = 0.0;
  bool any_stall = false;
  for (std::size_t j = 0; j < kJoints; ++j) {
    const JointPlantParameters& p = params_[j];
    JointState& s = state_[j];
    delay_[j][head_] = u_in_[j];
    const double u = delay_[j][(head_ + kRing - p.delay_steps) % kRing];
    s.valve_u = u;
    const double tau = std::isfinite(load_nm[j]) ? load_nm[j] : 0.0;
    s.load_pressure_pa =
        tau >= 0.0 ? tau / p.displacement_push_m3_rad : tau / p.displacement_pull_m3_rad;
    const double k = p.spec.steady_velocity(u);
    const double opposing = (k >= 0.0 ? 1.0 : -1.0) * s.load_pressure_pa;
    const double factor =
        std::sqrt(std::clamp(1.0 - opposing / hydraulics_.supply_pressure_pa, 0.0, 2.0));
    w[j] = k * factor;
    s.stalled = k != 0.0 && factor == 0.0;
    any_stall = any_stall || s.stalled;
    flow += (w[j] >= 0.0 ? p.displacement_push_m3_rad : p.displacement_pull_m3_rad) *
            std::abs(w[j]);
  }
  const bool saturated = flow > hydraulics_.pump_flow_m3_s;
  const double scale = saturated ? hydraulics_.pump_flow_m3_s / flow : 1.0;
  if (saturated) ++pump_steps_;
  if (any_stall) ++stall_steps_;
  const double h = kPlantStepS;
  for (std::size_t j = 0; j < kJoints; ++j) {
    const JointPlantParameters& p = params_[j];
    JointState& s = state_[j];
    const double target = w[j] * scale;
    s.flow_m3_s = (target >= 0.0 ? p.displacement_push_m3_rad : p.displacement_pull_m3_rad) *
                  std::abs(target);
    s.pump_saturated = saturated;
    const double wm = p.mode_omega_rad_s, zm = p.spec.mode_damping_ratio;
    const bool second = p.spec.valve_order == 2;
    const double wn = p.omega_n_rad_s, z = p.spec.damping_ratio, tau_s = p.tau_s;
    // The linear dynamics with the target held: d/dt (q, v, a, x, x').
    const auto f = [&](const Derivs& y) {
      const double acc = second ? y.a : (target - y.v) / tau_s;
      const double jerk = second ? wn * wn * (target - y.v) - 2.0 * z * wn * y.a : 0.0;
      return Derivs{y.v, acc, jerk, y.xd, -wm * wm * y.x - 2.0 * zm * wm * y.xd - acc};
    };
    const auto add = [](const Derivs& y, const Derivs& d, double c) {
      return Derivs{y.q + c * d.q, y.v + c * d.v, y.a + c * d.a, y.x + c * d.x, y.xd + c * d.xd};
    };
    const Derivs y0{s.q_rad, s.v_rad_s, s.a_rad_s2, s.deflection_rad, s.deflection_rate_rad_s};
    const Derivs k1 = f(y0);
    const Derivs k2 = f(add(y0, k1, 0.5 * h));
    const Derivs k3 = f(add(y0, k2, 0.5 * h));
    const Derivs k4 = f(add(y0, k3, h));
    const Derivs y1 = add(add(add(add(y0, k1, h / 6.0), k2, h / 3.0), k3, h / 3.0), k4, h / 6.0);
    s.q_rad = y1.q;
    s.v_rad_s = y1.v;
    s.a_rad_s2 = second ? y1.a : (target - y1.v) / tau_s;
    s.deflection_rad = y1.x;
    s.deflection_rate_rad_s = y1.xd;
  }
}

JointArray Plant::read_encoders() noexcept {
  JointArray r{};
  for (std::size_t j = 0; j < kJoints; ++j) {
    const kin::HydraulicJointSpec& spec = params_[j].spec;
    double q = state_[j].q_rad;
    if (spec.encoder_noise_rad > 0.0) q += spec.encoder_noise_rad * random_.normal();
    if (spec.encoder_resolution_rad > 0.0) {
      q = spec.encoder_resolution_rad * std::round(q / spec.encoder_resolution_rad);
    }
    r[j] = q;
  }
  return r;
}

}  // namespace mla::joint
