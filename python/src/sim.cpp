// openmla.sim: the pursuit and the closed-loop connection simulations (mla/sim), their
// scenarios (the scenario files of docs/sim.md, built-in names or YAML text) and their results:
// the metrics as the text of `mla run` / `mla pursuit`'s metrics.json (the Python layer parses
// it into a dict) and the time series as numpy arrays. The simulations run with the GIL
// released; a scenario error is a ValueError naming the file, line and key.
#include <pybind11/stl.h>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "common.hpp"
#include "mla/connect/procedure.hpp"
#include "mla/kin/loading_arm.hpp"
#include "mla/sim/connection.hpp"
#include "mla/sim/connection_report.hpp"
#include "mla/sim/pose_prediction.hpp"
#include "mla/sim/pursuit.hpp"
#include "mla/sim/pursuit_report.hpp"
#include "mla/sim/scenario_file.hpp"

namespace mla::python {
namespace {

using sim::ConnectionScenario;
using sim::PursuitScenario;

template <typename T>
py::array_t<T> array_of(const std::vector<T>& v) {
  py::array_t<T> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

// (4, N): one row per actuated joint (phi, alpha, beta, gamma).
py::array_t<double> joints_of(const std::array<std::vector<double>, 4>& q) {
  const auto n = static_cast<py::ssize_t>(q[0].size());
  py::array_t<double> out({py::ssize_t{4}, n});
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < 4; ++k)
    for (py::ssize_t i = 0; i < n; ++i) o(k, i) = q[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)];
  return out;
}

py::array_t<double> xyz_of(const std::vector<std::array<double, 3>>& v) {
  const auto n = static_cast<py::ssize_t>(v.size());
  py::array_t<double> out({n, py::ssize_t{3}});
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) o(i, c) = v[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)];
  return out;
}

py::dict connection_series(const sim::ConnectionSeries& s) {
  py::dict d;
  d["t"] = array_of(s.t);
  d["phase"] = array_of(s.phase);
  d["alarm"] = array_of(s.alarm);
  d["alarm_cause"] = array_of(s.alarm_cause);
  d["target_distance_m"] = array_of(s.target_distance_m);
  d["coupler_error_m"] = array_of(s.coupler_error_m);
  d["manifold_distance_m"] = array_of(s.manifold_distance_m);
  d["clearance_m"] = array_of(s.clearance_m);
  d["clearance_estimate_m"] = array_of(s.clearance_estimate_m);
  d["clearance_stop_distance_m"] = array_of(s.clearance_stop_distance_m);
  d["clearance_closing_m"] = array_of(s.clearance_closing_m);
  d["q_target"] = joints_of(s.q_target);
  d["q_ref"] = joints_of(s.q_ref);
  d["q"] = joints_of(s.q);
  d["coupler_p0"] = xyz_of(s.coupler_p0);
  d["manifold_p0"] = xyz_of(s.manifold_p0);
  d["manifold_rpy"] = xyz_of(s.manifold_rpy);
  d["flng_rpy"] = xyz_of(s.flng_rpy);
  return d;
}

py::dict pursuit_series(const sim::PursuitSeries& s) {
  py::dict d;
  d["t"] = array_of(s.t);
  d["x_err_m"] = array_of(s.x_err_m);
  d["q_target"] = joints_of(s.q_target);
  d["q_ref"] = joints_of(s.q_ref);
  d["q"] = joints_of(s.q);
  d["qd_ref"] = joints_of(s.qd_ref);
  d["qdd_ref"] = joints_of(s.qdd_ref);
  d["setpoint"] = joints_of(s.setpoint);
  d["manifold_y_m"] = array_of(s.manifold_y_m);
  d["manifold_z_m"] = array_of(s.manifold_z_m);
  return d;
}

std::string data_dir_or_env(const std::string& data_dir) {
  if (!data_dir.empty()) return data_dir;
  const char* env = std::getenv("MLA_DATA_DIR");
  return env ? env : "";
}

template <typename Scenario>
void bind_common(py::class_<Scenario>& c) {
  c.def_readonly("name", &Scenario::name)
      .def_readonly("arm", &Scenario::arm)
      .def_readonly("seed", &Scenario::seed)
      .def_readonly("duration_s", &Scenario::duration_s, "Longest simulated time [s].")
      .def_readonly("controller_period_s", &Scenario::controller_period_s, "T_e [s].")
      .def_property_readonly("joints", [](const Scenario& s) { return std::string(sim::to_string(s.joints)); })
      .def_property_readonly(
          "joint_limits",
          [](const Scenario& s) {
            const kin::ArmModel arm = s.arm_model();
            py::list out;
            for (int j : kin::kActuatedJoints) {
              const auto& spec = arm.joints[static_cast<std::size_t>(j)];
              // The joint drive's limits: deceleration bounded as the acceleration.
              out.append(py::make_tuple(spec.velocity_max_rad_s, spec.acceleration_max_rad_s2,
                                        spec.acceleration_max_rad_s2, spec.jerk_max_rad_s3));
            }
            return out;
          },
          "The actuated joints' limits (v_max, a_max, d_max, j_max) [rad/s, rad/s^2, rad/s^3], "
          "phi, alpha, beta, gamma, as the joint drive uses them (Table 5.5).")
      .def("arm_model", &Scenario::arm_model, "The arm the scenario runs (an openmla.kin.ArmModel).")
      .def_property_readonly("horizon", [](const Scenario& s) { return s.planner.horizon; })
      .def_property_readonly("planning_period_s", [](const Scenario& s) { return s.planner.planning_period_s; })
      .def(
          "with_overrides",
          [](const Scenario& s, std::optional<std::string> joints, std::optional<double> duration_s,
             std::optional<int> horizon, std::optional<int> steps) {
            Scenario out = s;
            if (joints) out.joints = sim::joint_kind_from_string(*joints);
            if (duration_s) out.duration_s = *duration_s;
            if (horizon) out.planner.horizon = *horizon;
            if (steps) out.planner.planning_period_s = *steps * out.controller_period_s;
            out.validate();
            return out;
          },
          py::kw_only(), py::arg("joints") = std::nullopt, py::arg("duration_s") = std::nullopt,
          py::arg("horizon") = std::nullopt, py::arg("steps") = std::nullopt,
          "A copy with the flags of `mla run` / `mla pursuit` applied (--joints, --duration, "
          "--horizon, --steps), validated (ValueError names the field).");
}

}  // namespace

void bind_sim(py::module_& m) {
  py::list phases;
  for (int p = 0; p < connect::kPhaseCount; ++p) phases.append(connect::to_string(static_cast<connect::Phase>(p)));
  m.attr("PHASES") = phases;
  py::list causes;
  for (int c = 0; c < connect::kAlarmCauseCount; ++c)
    causes.append(connect::to_string(static_cast<connect::AlarmCause>(c)));
  m.attr("ALARM_CAUSES") = causes;
  m.attr("ACTUATED_JOINTS") = py::make_tuple("phi", "alpha", "beta", "gamma");

  py::class_<ConnectionScenario> cs(m, "ConnectionScenario",
                                    "A connection scenario (`mla run`), parsed and validated.");
  bind_common(cs);
  cs.def_property_readonly("planner", [](const ConnectionScenario& s) { return std::string(sim::to_string(s.planner_kind)); })
      .def_property_readonly("reference", [](const ConnectionScenario& s) { return std::string(sim::to_string(s.reference)); });
  py::class_<PursuitScenario> ps(m, "PursuitScenario",
                                 "A pursuit scenario (`mla pursuit`), parsed and validated.");
  bind_common(ps);
  ps.def_readonly("warmup_s", &PursuitScenario::warmup_s);

  m.def("builtin_connection_scenario_names", &sim::builtin_connection_scenario_names);
  m.def("builtin_pursuit_scenario_names", &sim::builtin_pursuit_scenario_names);
  m.def(
      "load_connection_scenario",
      [](const std::string& name_or_path, std::optional<std::uint64_t> seed, const std::string& data_dir) {
        return sim::load_connection_scenario(name_or_path, seed, data_dir_or_env(data_dir));
      },
      py::arg("name_or_path"), py::arg("seed") = std::nullopt, py::arg("data_dir") = "",
      "A built-in connection scenario or a scenario file; seed overrides the file's.");
  m.def(
      "parse_connection_scenario",
      [](const std::string& text, const std::string& source, std::optional<std::uint64_t> seed,
         const std::string& data_dir) {
        return sim::parse_connection_scenario(text, source, seed, data_dir_or_env(data_dir));
      },
      py::arg("text"), py::arg("source") = "<text>", py::arg("seed") = std::nullopt,
      py::arg("data_dir") = "",
      "A connection scenario from YAML text (docs/sim.md); `source` names it in errors.");
  m.def(
      "load_pursuit_scenario",
      [](const std::string& name_or_path, std::optional<std::uint64_t> seed, const std::string& data_dir) {
        return sim::load_pursuit_scenario(name_or_path, seed, data_dir_or_env(data_dir));
      },
      py::arg("name_or_path"), py::arg("seed") = std::nullopt, py::arg("data_dir") = "");
  m.def(
      "parse_pursuit_scenario",
      [](const std::string& text, const std::string& source, std::optional<std::uint64_t> seed,
         const std::string& data_dir) {
        return sim::parse_pursuit_scenario(text, source, seed, data_dir_or_env(data_dir));
      },
      py::arg("text"), py::arg("source") = "<text>", py::arg("seed") = std::nullopt,
      py::arg("data_dir") = "");

  m.def(
      "_run_connection",
      [](const ConnectionScenario& scenario) {
        sim::ConnectionResult r;
        std::string metrics;
        {
          py::gil_scoped_release release;
          r = sim::run_connection(scenario);
          metrics = sim::connection_metrics_json(r);
        }
        py::list events;
        for (const auto& e : r.events) events.append(py::make_tuple(e.t_s, e.what));
        return py::make_tuple(metrics, connection_series(r.series), events);
      },
      py::arg("scenario"),
      "Runs the connection; returns (metrics.json text, series dict, events [(t_s, what)]).");
  m.def(
      "_run_pursuit",
      [](const PursuitScenario& scenario, const std::string& planner, const std::string& reference,
         const std::string& predictor, const std::string& model) {
        const auto planner_kind = sim::planner_kind_from_string(planner);
        const auto reference_kind = sim::reference_kind_from_string(reference);
        sim::PursuitResult r;
        std::string metrics;
        {
          py::gil_scoped_release release;
          std::unique_ptr<sim::PosePrediction> prediction;
          if (reference_kind == sim::ReferenceKind::Predicted) {
            prediction = std::make_unique<sim::PosePrediction>(sim::simulation_predictor(
                model, predictor, scenario.arm_model().scale, scenario.scene.get(), *scenario.motion,
                scenario.seed, 0.0));  // the pursuit feeds it the true poses
          }
          r = sim::run_pursuit(scenario, planner_kind, reference_kind, prediction.get());
          metrics = sim::pursuit_metrics_json(r, scenario.seed);
        }
        return py::make_tuple(metrics, pursuit_series(r.series), r.events);
      },
      py::arg("scenario"), py::arg("planner"), py::arg("reference"), py::arg("predictor"),
      py::arg("model"),
      "Runs the pursuit; returns (metrics.json text, series dict, events).");

  m.def(
      "target_demand",
      [](const DoubleArray& q_target, double dt_s, const std::vector<std::array<double, 4>>& limits,
         std::size_t first) {
        require(q_target.ndim() == 2 && q_target.shape(0) == 4,
                "q_target: expected shape (4, N) (phi, alpha, beta, gamma [rad])");
        require(limits.size() == 4, "limits: expected 4 tuples (v_max, a_max, d_max, j_max)");
        require(dt_s > 0.0, "dt_s = " + std::to_string(dt_s) + " must be positive");
        std::array<std::vector<double>, 4> q;
        std::array<otg::Limits, 4> l;
        for (int k = 0; k < 4; ++k) {
          q[k].assign(q_target.data(k, 0), q_target.data(k, 0) + q_target.shape(1));
          l[k] = {limits[k][0], limits[k][1], limits[k][2], limits[k][3]};
        }
        const sim::TargetDemand d = sim::target_demand(q, dt_s, l, first);
        py::dict out;
        out["velocity_ratio"] = to_array(d.velocity_ratio);
        out["acceleration_ratio"] = to_array(d.acceleration_ratio);
        out["jerk_ratio"] = to_array(d.jerk_ratio);
        out["within_limits_fraction"] = d.within_limits_fraction;
        out["error_lower_bound_rad"] = to_array(d.error_lower_bound_rad);
        return out;
      },
      py::arg("q_target"), py::arg("dt_s"), py::arg("limits"), py::arg("first") = 0,
      "How hard joint targets (4, N) sampled every dt_s are to follow within their limits: the "
      "largest derivative / limit ratios, the fraction of samples within every limit, and a "
      "lower bound of any motion's joint error [rad] (the pursuit's target_demand).");
}

}  // namespace mla::python
