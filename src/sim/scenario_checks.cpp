#include "mla/sim/scenario_checks.hpp"

#include "mla/core/yaml_reader.hpp"  // format_number
#include "mla/sim/joint_drive.hpp"   // planning_steps_of

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mla::sim {
namespace {

std::string box(const kin::FlangingArea& a) {
  std::ostringstream s;
  s << "x [" << a.min_m.x() << ", " << a.max_m.x() << "] y [" << a.min_m.y() << ", "
    << a.max_m.y() << "] z [" << a.min_m.z() << ", " << a.max_m.z() << "] m";
  return s.str();
}

std::string point(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ") m";
  return s.str();
}

}  // namespace

void check_loop_timing(const std::string& where, bool has_motion, double duration_s,
                       double controller_period_s, const plan::PlannerOptions& planner) {
  const auto positive = [&](const char* field, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw std::invalid_argument(where + field + " = " + core::format_number(value) +
                                  ": must be > 0");
    }
  };
  if (!has_motion) throw std::invalid_argument(where + "no manifold motion");
  positive("duration_s", duration_s);
  positive("controller_period_s", controller_period_s);
  try {
    planner.validate();
    (void)planning_steps_of(planner.planning_period_s, controller_period_s);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + "planning: " + e.what());
  }
}

void check_motion_for_arm(const ManifoldMotion& motion, const kin::ArmModel& arm,
                          const std::string& where) {
  // The mean over 120 s at 1 s: the rest position of the sine motions exactly at t = 0, and
  // within centimetres of the sea's mean at full scale.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  constexpr int kSamples = 120;
  for (int i = 0; i < kSamples; ++i) mean += motion.at(static_cast<double>(i)).X_0m.translation();
  mean /= kSamples;
  if (!mean.allFinite() || !arm.flanging_area.contains(mean)) {
    throw std::invalid_argument(where + "the manifold's mean position " + point(mean) +
                                " is outside the flanging area of arm '" + arm.name + "' (" +
                                box(arm.flanging_area) +
                                "): the motion is placed for another arm (set its motion "
                                "for this arm)");
  }
}

void check_model_for_arm(const predict::Predictor& model, const kin::ArmModel& arm,
                         const std::string& source) {
  const double tn = model.shape().tn_s;
  const double expected = 0.8 * std::sqrt(arm.scale);
  if (!(std::fabs(tn / expected - 1.0) <= 0.05)) {
    std::ostringstream msg;
    msg << "model '" << source << "': T_n = " << tn << " s, but the arm '" << arm.name
        << "' (scale " << arm.scale << ") needs the Froude-scaled " << expected
        << " s: the model was trained for another scale";
    throw std::invalid_argument(msg.str());
  }
  // Persistence learns nothing (its normalization is the identity): no position to check.
  if (model.kind() == predict::PredictorKind::Persistence) return;
  // The distance of the manifold from the arm foot scales with the arm: the model's (its
  // normalization mean, wherever `mla sea` placed the manifold) must be within a factor 2 of
  // the flanging area's.
  const Eigen::Vector3d trained = model.normalization().mean.head<3>();
  const double ratio = trained.norm() / arm.flanging_area.center_m().norm();
  if (!(ratio >= 0.5 && ratio <= 2.0)) {
    std::ostringstream msg;
    msg << "model '" << source << "': trained on a manifold " << trained.norm()
        << " m from the arm foot, " << ratio << " times the " << arm.flanging_area.center_m().norm()
        << " m of arm '" << arm.name << "' (scale " << arm.scale
        << "): the model was trained for another arm or scale";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace mla::sim
