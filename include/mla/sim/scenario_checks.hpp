// Consistency checks of a simulation scenario against its arm, made before a run: the manifold
// motion must be placed for this arm, and a loaded predictor model must have been trained for
// the arm's scale. Each throws std::invalid_argument with the reason and the values.
#pragma once

#include <string>

#include "mla/kin/loading_arm.hpp"
#include "mla/plan/predictive_planner.hpp"
#include "mla/predict/predictor.hpp"
#include "mla/sim/manifold_motion.hpp"

namespace mla::sim {

// The timing both closed loops share: a manifold motion (`has_motion`), a duration and a
// controller period T_e [s] that are finite and > 0, and a valid planner whose period T_p is a
// whole number of T_e. `where` prefixes the message ("FIELD = VALUE: why").
void check_loop_timing(const std::string& where, bool has_motion, double duration_s,
                       double controller_period_s, const plan::PlannerOptions& planner);

// The manifold's mean position over the first minutes (the rest pose of a sine, the mean of a
// sea) must lie in the arm's flanging area: a motion placed for another arm (say the DCMA's
// manifold with the 1/4-scale OLAF) is refused. `where` prefixes the message.
void check_motion_for_arm(const ManifoldMotion& motion, const kin::ArmModel& arm,
                          const std::string& where);

// A predictor model for the arm: its sampling time T_n must be the Froude-scaled
// 0.8 s sqrt(arm.scale) (within 5 %), and the distance from the arm foot of the manifold it
// was trained on (its normalization mean; not for persistence, which learns nothing) within a
// factor 2 of the flanging area's (a model of the other scale is 4 times off). `source` (the
// model file) names it.
void check_model_for_arm(const predict::Predictor& model, const kin::ArmModel& arm,
                         const std::string& source);

}  // namespace mla::sim
