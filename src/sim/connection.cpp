#include "mla/sim/connection.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "mla/kin/arm_file.hpp"
#include "mla/predict/predictor.hpp"
#include "mla/sea/pose.hpp"
#include "mla/sim/connection_controller.hpp"
#include "mla/sim/connection_plant.hpp"
#include "mla/sim/connection_recorder.hpp"
#include "mla/sim/scenario_checks.hpp"

namespace mla::sim {

std::unique_ptr<PosePrediction> make_scenario_prediction(const ConnectionScenario& sc) {
  const kin::ArmModel arm = sc.arm_model();
  // The total station's noise at the manifold's range (the centre of the flanging area).
  const double noise = total_station_sigma(sc.total_station, arm.flanging_area.center_m().norm());
  std::unique_ptr<predict::Predictor> predictor = simulation_predictor(
      sc.predictor_model, sc.predictor_kind, arm.scale, sc.scene.get(), *sc.motion, sc.seed,
      noise);
  if (!sc.predictor_model.empty()) check_model_for_arm(*predictor, arm, sc.predictor_model);
  return std::make_unique<PosePrediction>(std::move(predictor));
}

int ConnectionScenario::planning_steps() const noexcept {
  return static_cast<int>(std::lround(planner.planning_period_s / controller_period_s));
}

void ConnectionScenario::validate() const {
  const std::string where = "scenario '" + name + "': ";
  auto fail = [&](const std::string& field, double value, const std::string& what) {
    std::ostringstream msg;
    msg << where << field << " = " << value << ": " << what;
    throw std::invalid_argument(msg.str());
  };
  check_loop_timing(where, motion != nullptr, duration_s, controller_period_s, planner);
  for (const SensorSpec* s : {&total_station, &imu}) {
    const std::string which = s == &imu ? "sensors.imu" : "sensors.total_station";
    if (!(s->rate_hz > 0.0) || !std::isfinite(s->rate_hz)) fail(which + ".rate_hz", s->rate_hz, "must be > 0");
    if (!(s->latency_s >= 0.0)) fail(which + ".latency_s", s->latency_s, "must be >= 0");
    if (!(s->timeout_s > 1.0 / s->rate_hz)) {
      fail(which + ".timeout_s", s->timeout_s, "must exceed the sample period");
    }
  }
  try {
    procedure.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + e.what());
  }
  for (std::size_t i = 0; i < faults.size(); ++i) {
    faults[i].validate(where + "faults[" + std::to_string(i) + "]");
    if (faults[i].kind == FaultKind::ValveStuck && joints != JointKind::Hydraulic) {
      throw std::invalid_argument(where + "faults[" + std::to_string(i) +
                                  "]: valve_stuck needs joints = hydraulic (ideal joints have "
                                  "no valves)");
    }
  }
  if (reference == HorizonReference::Predicted && predictor_model.empty()) {
    try {
      (void)predict::predictor_kind_from_string(predictor_kind);
    } catch (const std::exception& e) {
      throw std::invalid_argument(where + "predictor '" + predictor_kind + "': " + e.what());
    }
  }
  const kin::ArmModel model = arm_model();
  check_motion_for_arm(*motion, model, where);
  check_joint_model(joints, model, controller_period_s, where);
}

InstallationGeometry scenario_installation(const ConnectionScenario& sc, const kin::ArmModel& arm) {
  if (!sc.scene) return reference_installation(arm.scale);
  const sea::Scene& scene = *sc.scene;
  auto dims = [&](const sea::VesselModel& v, const HullDimensions& reference) {
    return HullDimensions{v.length_m(), v.beam_m(), reference.freeboard_m * scene.length_scale,
                          v.draft_m()};
  };
  return installation_geometry(scene.layout, dims(scene.flng, reference_flng_dimensions()),
                               dims(scene.lngc, reference_lngc_dimensions()), scene.length_scale);
}

// One PLC cycle: the plant's sensors and operator, the controller, the joints under its command.
ConnectionResult run_connection(const ConnectionScenario& sc, const ProgressCallback& progress) {
  sc.validate();
  const auto wall_start = std::chrono::steady_clock::now();
  ConnectionPlant plant(sc);
  ConnectionController controller(sc, sc.motion.get(), pose_vector(sc.motion->at(0.0).X_0m));
  const double te = sc.controller_period_s;
  const long steps = static_cast<long>(std::llround(sc.duration_s / te));
  double next_progress = 1.0;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * te;
    const ControllerInput input = controller_input(t, plant.sense(t));
    plant.apply(t, controller.cycle(input));
    if (progress && t >= next_progress) {
      progress(t, sc.duration_s);
      next_progress += 1.0;
    }
    if (plant.finished()) break;  // back in the parking pose
  }
  ConnectionResult result = plant.finish();
  merge_controller_log(result, controller.finish());
  result.metrics.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace mla::sim

