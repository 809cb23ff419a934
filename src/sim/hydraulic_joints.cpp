#include "mla/sim/hydraulic_joints.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <mutex>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "mla/core/parse.hpp"
#include "mla/core/yaml_reader.hpp"
#include "mla/joint/experiments.hpp"

namespace mla::sim {

namespace {

const kin::ArmHydraulics& hydraulics_of(const kin::ArmModel& arm) {
  if (!arm.hydraulics) {
    throw std::invalid_argument(arm.source +
                                ": no hydraulics section: the hydraulic joints need it "
                                "(docs/joint.md)");
  }
  return *arm.hydraulics;
}

// K^-1 of joint j, identified by the thesis' sweep once per distinct hydraulics (the sweep is
// 5.6 min of plant time per joint, more than most runs): the runs of a process that share an
// arm (a campaign, the tests) reuse it. Thread-safe; the last kCached distinct arms are kept.
ident::Compensation compensation_of(const kin::ArmHydraulics& h, int j, const std::string& source) {
  struct Entry {
    kin::ArmHydraulics hydraulics;
    std::array<std::optional<ident::Compensation>, joint::kJoints> inverse;
  };
  constexpr std::size_t kCached = 8;
  static std::mutex mutex;
  static std::deque<Entry> cache;
  const auto k = static_cast<std::size_t>(j);
  {
    const std::lock_guard<std::mutex> lock(mutex);
    for (const Entry& e : cache) {
      if (e.hydraulics == h && e.inverse[k]) return *e.inverse[k];
    }
  }
  ident::Compensation inverse = joint::identify_gain_curve(h, j, source).inverse;
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = std::find_if(cache.begin(), cache.end(), [&](const Entry& e) { return e.hydraulics == h; });
  if (it == cache.end()) {
    if (cache.size() == kCached) cache.pop_front();
    cache.push_back({h, {}});
    it = cache.end() - 1;
  }
  it->inverse[k] = inverse;
  return inverse;
}

joint::JointController controller_of(const kin::ArmModel& arm, int j, double te) {
  const kin::ArmHydraulics& h = hydraulics_of(arm);
  return joint::JointController(joint::gains_of(h.joints[static_cast<std::size_t>(j)]),
                                compensation_of(h, j, arm.source), te, h.derivative_samples);
}

double response_lag_of(const kin::ArmModel& arm) {
  double lag = 0.0;
  for (const kin::HydraulicJointSpec& j : hydraulics_of(arm).joints) {
    lag = std::max(lag, j.delay_s + 1.0 / (2.0 * std::numbers::pi * j.bandwidth_hz));
  }
  return lag;
}

const kin::ArmModel& with_inertia(const kin::ArmModel& arm) {
  if (!arm.inertia) {
    throw std::invalid_argument(arm.source +
                                ": no inertial data (links): the hydraulic joints' loads need "
                                "it (docs/dyn.md)");
  }
  return arm;
}

}  // namespace

HydraulicJointControllers::HydraulicJointControllers(const kin::ArmModel& arm,
                                                     double controller_period_s)
    : controllers_{controller_of(arm, 0, controller_period_s),
                   controller_of(arm, 1, controller_period_s),
                   controller_of(arm, 2, controller_period_s)},
      response_lag_s_(response_lag_of(arm)) {}

void HydraulicJointControllers::reset(
    const std::array<double, kArmActuatedJoints>& encoders_rad) noexcept {
  for (std::size_t j = 0; j < joint::kJoints; ++j) controllers_[j].reset(encoders_rad[j]);
  velocity_.fill(0.0);
}

JointCommand HydraulicJointControllers::command(
    const std::array<otg::Sample, kArmActuatedJoints>& reference,
    const std::array<double, kArmActuatedJoints>& encoders_rad) noexcept {
  JointCommand c;
  c.reference = reference;
  for (std::size_t j = 0; j < joint::kJoints; ++j) {
    c.valve[j] = controllers_[j].update({reference[j].p, reference[j].v, reference[j].a},
                                        encoders_rad[j]);
    velocity_[j] = controllers_[j].terms().measured_velocity;
  }
  velocity_[3] = reference[3].v;  // gamma: no controller, it follows its reference
  return c;
}

HydraulicJointPlant::HydraulicJointPlant(const kin::ArmModel& arm, std::uint64_t seed)
    : plant_(hydraulics_of(arm), seed, arm.source), load_(with_inertia(arm)) {}

void HydraulicJointPlant::reset(const std::array<double, kArmActuatedJoints>& angles_rad) noexcept {
  joint::JointArray q{};
  for (std::size_t j = 0; j < joint::kJoints; ++j) q[j] = angles_rad[j];
  plant_.reset(q);
  gamma_rad_ = angles_rad[3];
  const joint::JointArray e = plant_.read_encoders();
  for (std::size_t j = 0; j < joint::kJoints; ++j) encoders_[j] = e[j];
  encoders_[3] = gamma_rad_;
}

void HydraulicJointPlant::hold_at(const std::array<double, kArmActuatedJoints>& angles_rad) noexcept {
  joint::JointArray q{};
  for (std::size_t j = 0; j < joint::kJoints; ++j) q[j] = angles_rad[j];
  plant_.place(q);
  gamma_rad_ = angles_rad[3];
  const joint::JointArray e = plant_.read_encoders();
  for (std::size_t j = 0; j < joint::kJoints; ++j) encoders_[j] = e[j];
  encoders_[3] = gamma_rad_;
}

void HydraulicJointPlant::step(const JointCommand& command, double dt_s) noexcept {
  joint::JointArray u{}, q{}, qd{};
  for (std::size_t j = 0; j < joint::kJoints; ++j) {
    u[j] = stuck_[j] ? 0.0 : command.valve[j];
    const joint::JointState& s = plant_.state(static_cast<int>(j));
    q[j] = s.q_rad;
    qd[j] = s.v_rad_s;
  }
  // The joints' own inertia is in the valve dynamics (Table 3.3 was measured on the arm): the
  // load is the rest of the dynamics, gravity and the velocity terms (qdd = 0).
  const dyn::BaseMotion still;
  const joint::JointArray load = load_.torques(q, qd, {}, 0.0, command.reference[3].p, still);
  if (!plant_.step(u, load, dt_s)) ++refused_;
  const joint::JointArray e = plant_.read_encoders();
  for (std::size_t j = 0; j < joint::kJoints; ++j) encoders_[j] = e[j];
  gamma_rad_ = command.reference[3].p;
  encoders_[3] = gamma_rad_;
}

std::array<double, kArmActuatedJoints> HydraulicJointPlant::angles_rad() const noexcept {
  std::array<double, kArmActuatedJoints> q{};
  for (int j = 0; j < joint::kJoints; ++j) q[static_cast<std::size_t>(j)] = plant_.state(j).q_rad;
  q[3] = gamma_rad_;
  return q;
}

HydraulicJoints::HydraulicJoints(const kin::ArmModel& arm, double controller_period_s,
                                 std::uint64_t seed)
    : te_(controller_period_s),
      controllers_((check(arm, controller_period_s), arm), controller_period_s),
      plant_(arm, seed) {}

void HydraulicJoints::check(const kin::ArmModel& arm, double controller_period_s) {
  (void)hydraulics_of(arm);
  (void)with_inertia(arm);
  const double n = controller_period_s / joint::kPlantStepS;
  if (!(n >= 1.0) || std::abs(n - std::round(n)) > 1e-9 * n) {
    throw std::invalid_argument("the controller period " +
                                core::format_number(controller_period_s, 6) +
                                " s is not a whole number of the hydraulic plant's 1 ms steps");
  }
}

void HydraulicJoints::reset(const std::array<otg::State, kArmActuatedJoints>& state) noexcept {
  std::array<double, kArmActuatedJoints> q{};
  for (std::size_t j = 0; j < kArmActuatedJoints; ++j) q[j] = state[j].p;
  plant_.reset(q);
  controllers_.reset(plant_.encoders_rad());
  error_max_.fill(0.0);
}

std::array<otg::Sample, kArmActuatedJoints> HydraulicJoints::step(
    const std::array<otg::Sample, kArmActuatedJoints>& reference, double dt_s) noexcept {
  if (std::abs(dt_s - te_) > 1e-9 * te_) ++mismatches_;
  const JointCommand command = controllers_.command(reference, plant_.encoders_rad());
  plant_.step(command, dt_s);
  const std::array<double, kArmActuatedJoints> q = plant_.angles_rad();
  const std::array<double, kArmActuatedJoints> v = controllers_.measured_velocity_rad_s();
  std::array<otg::Sample, kArmActuatedJoints> out = reference;  // gamma: ideal
  for (std::size_t j = 0; j < joint::kJoints; ++j) {
    error_max_[j] = std::max(error_max_[j], std::abs(q[j] - reference[j].p));
    out[j] = {plant_.encoders_rad()[j], v[j], plant_.acceleration_rad_s2(static_cast<int>(j)), 0.0};
  }
  return out;
}

double HydraulicJoints::tracking_error_max_rad() const noexcept {
  return *std::max_element(error_max_.begin(), error_max_.end());
}

const char* to_string(JointKind kind) noexcept {
  return kind == JointKind::Hydraulic ? "hydraulic" : "ideal";
}

JointKind joint_kind_from_string(const std::string& text) {
  if (text == "hydraulic") return JointKind::Hydraulic;
  if (text == "ideal") return JointKind::Ideal;
  throw std::invalid_argument("unknown joints '" + core::printable(text) + "' (expected hydraulic or ideal)");
}

void check_joint_model(JointKind kind, const kin::ArmModel& arm, double controller_period_s,
                       const std::string& where) {
  if (kind != JointKind::Hydraulic) return;
  try {
    HydraulicJoints::check(arm, controller_period_s);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + "joints = hydraulic: " + e.what());
  }
}

namespace {

// Ideal joints, split: the references are the command, the angles follow them exactly.
class IdealJointControllers final : public JointControllers {
 public:
  void reset(const std::array<double, kArmActuatedJoints>&) noexcept override { velocity_.fill(0.0); }
  [[nodiscard]] JointCommand command(const std::array<otg::Sample, kArmActuatedJoints>& reference,
                                     const std::array<double, kArmActuatedJoints>&)
      noexcept override {
    for (std::size_t j = 0; j < kArmActuatedJoints; ++j) velocity_[j] = reference[j].v;
    return {reference, {}};
  }
  [[nodiscard]] std::array<double, kArmActuatedJoints> measured_velocity_rad_s()
      const noexcept override {
    return velocity_;
  }

 private:
  std::array<double, kArmActuatedJoints> velocity_{};
};

class IdealJointPlant final : public JointPlant {
 public:
  void reset(const std::array<double, kArmActuatedJoints>& angles_rad) noexcept override {
    angles_ = angles_rad;
  }
  void step(const JointCommand& command, double) noexcept override {
    for (std::size_t j = 0; j < kArmActuatedJoints; ++j) angles_[j] = command.reference[j].p;
  }
  [[nodiscard]] const std::array<double, kArmActuatedJoints>& encoders_rad()
      const noexcept override {
    return angles_;
  }
  [[nodiscard]] std::array<double, kArmActuatedJoints> angles_rad() const noexcept override {
    return angles_;
  }

 private:
  std::array<double, kArmActuatedJoints> angles_{};
};

}  // namespace

std::unique_ptr<JointControllers> make_joint_controllers(JointKind kind, const kin::ArmModel& arm,
                                                         double controller_period_s) {
  if (kind == JointKind::Ideal) return std::make_unique<IdealJointControllers>();
  HydraulicJoints::check(arm, controller_period_s);
  return std::make_unique<HydraulicJointControllers>(arm, controller_period_s);
}

std::unique_ptr<JointPlant> make_joint_plant(JointKind kind, const kin::ArmModel& arm,
                                             std::uint64_t seed) {
  if (kind == JointKind::Ideal) return std::make_unique<IdealJointPlant>();
  return std::make_unique<HydraulicJointPlant>(arm, seed);
}

std::unique_ptr<JointModel> make_joint_model(JointKind kind, const kin::ArmModel& arm,
                                             double controller_period_s, std::uint64_t seed) {
  if (kind == JointKind::Ideal) return std::make_unique<IdealJoints>();
  return std::make_unique<HydraulicJoints>(arm, controller_period_s, seed);
}

}  // namespace mla::sim
