// openmla.predict and openmla.plan: the manifold-motion predictors (training, evaluation, model
// files; mla/predict) and the predictive planner (mla/plan). Series are numpy arrays of shape
// (N, 6), one row per sample: x, y, z [m], roll, pitch, yaw [rad] of 0_P_m.
#include <pybind11/stl.h>

#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "common.hpp"
#include "mla/otg/types.hpp"
#include "mla/plan/predictive_planner.hpp"
#include "mla/predict/campaign.hpp"
#include "mla/predict/evaluation.hpp"
#include "mla/predict/model_file.hpp"
#include "mla/predict/predictor.hpp"
#include "mla/predict/series.hpp"
#include "mla/predict/training.hpp"

namespace mla::python {
namespace {

namespace mp = mla::predict;

py::array_t<double> rows_of(const mp::Matrix6X& values) {
  const auto n = static_cast<py::ssize_t>(values.cols());
  py::array_t<double> out({n, py::ssize_t{6}});
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i)
    for (int d = 0; d < 6; ++d) o(i, d) = values(d, i);
  return out;
}

mp::Matrix6X matrix_of(const DoubleArray& rows, const char* name) {
  require(rows.ndim() == 2 && rows.shape(1) == 6,
          std::string(name) + ": expected shape (N, 6) (x, y, z [m], roll, pitch, yaw [rad])");
  mp::Matrix6X m(6, rows.shape(0));
  for (py::ssize_t i = 0; i < rows.shape(0); ++i)
    for (int d = 0; d < 6; ++d) m(d, i) = rows.at(i, d);
  return m;
}

py::object json_to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

}  // namespace

void bind_predict(py::module_& m) {
  m.attr("THESIS_TN_S") = mp::kThesisTnS;

  py::class_<mp::MotionSeries>(m, "MotionSeries",
                               "A 0_P_m series on a uniform grid: values (N, 6), dt_s, t0_s.")
      .def(py::init([](const DoubleArray& values, double dt_s, double t0_s, const std::string& source) {
             require(dt_s > 0.0 && std::isfinite(dt_s), "dt_s = " + std::to_string(dt_s) + " must be positive");
             mp::MotionSeries s;
             s.values = matrix_of(values, "values");
             s.dt_s = dt_s;
             s.t0_s = t0_s;
             s.source = source;
             return s;
           }),
           py::arg("values"), py::arg("dt_s"), py::arg("t0_s") = 0.0, py::arg("source") = "python")
      .def_property_readonly("values", [](const mp::MotionSeries& s) { return rows_of(s.values); })
      .def_readonly("dt_s", &mp::MotionSeries::dt_s)
      .def_readonly("t0_s", &mp::MotionSeries::t0_s)
      .def_readonly("source", &mp::MotionSeries::source)
      .def("__len__", [](const mp::MotionSeries& s) { return s.size(); })
      .def("segment", &mp::MotionSeries::segment, py::arg("start"), py::arg("count"));

  m.def(
      "read_sea_csv",
      [](const std::string& path, double tn_s) { return mp::read_sea_csv(path, tn_s); },
      py::arg("path"), py::arg("tn_s"),
        "The rel_* columns of a `mla sea` CSV resampled at T_n [s]. ValueError names the line.");
  m.def(
      "resample",
      [](const std::vector<double>& t, const DoubleArray& values, double tn_s) {
        return mp::resample(t, matrix_of(values, "values"), tn_s);
      },
      py::arg("t"), py::arg("values"), py::arg("tn_s"),
      "A series resampled at T_n from samples at times t [s] (e.g. sea.synthesize()'s relative).");

  py::class_<mp::Predictor, std::shared_ptr<mp::Predictor>>(
      m, "Predictor", "A trained predictor of the manifold pose (persistence, linear, ann...).")
      .def_property_readonly("kind", [](const mp::Predictor& p) { return std::string(mp::to_string(p.kind())); })
      .def_property_readonly("tn_s", [](const mp::Predictor& p) { return p.shape().tn_s; })
      .def_property_readonly("input_samples", [](const mp::Predictor& p) { return p.shape().input_samples; })
      .def_property_readonly("horizon_steps", [](const mp::Predictor& p) { return p.shape().horizon_steps; })
      .def_property_readonly(
          "training",
          [](const mp::Predictor& p) {
            const auto& t = p.training();
            py::dict d;
            d["trainer"] = t.trainer;
            d["data_source"] = t.data_source;
            d["samples"] = t.samples;
            d["seconds"] = t.seconds;
            d["restarts"] = t.restarts;
            d["iterations"] = t.iterations;
            d["train_mse"] = t.train_mse;
            d["ridge_lambda"] = t.ridge_lambda;
            d["seed"] = t.seed;
            return d;
          },
          "Training metadata (trainer, samples, seconds, ...).")
      .def(
          "predict",
          [](mp::Predictor& p, const DoubleArray& history) {
            const mp::Matrix6X h = matrix_of(history, "history");
            require(h.cols() == p.shape().input_samples,
                    "history: expected " + std::to_string(p.shape().input_samples) +
                        " rows (N_i), got " + std::to_string(h.cols()));
            mp::Matrix6X out(6, p.shape().horizon_steps);
            if (!p.predict(h, out)) throw std::invalid_argument("history: not finite");
            return rows_of(out);
          },
          py::arg("history"),
          "The H future poses (H, 6) from the N_i past ones (N_i, 6), oldest first, at T_n.")
      .def("save", [](const mp::Predictor& p, const std::string& path) { mp::save_model(p, path); },
           py::arg("path"), "Writes the model file (JSON, docs/predict.md).");

  m.def(
      "load_model",
      [](const std::string& path) { return std::shared_ptr<mp::Predictor>(mp::load_model(path)); },
      py::arg("path"), "A model file written by `mla predict train` or Predictor.save().");
  m.def(
      "train",
      [](const std::string& kind, const mp::MotionSeries& data, double tn_s, int input_samples,
         int horizon_steps, double ridge_lambda, int hidden, const std::string& trainer,
         int restarts, int max_iterations, std::uint64_t seed) {
        mp::PredictorShape shape;
        shape.tn_s = tn_s;
        shape.input_samples = input_samples;
        shape.horizon_steps = horizon_steps;
        shape.validate();
        mp::TrainingSettings settings;
        settings.linear.ridge_lambda = ridge_lambda;
        settings.ann.hidden = hidden;
        settings.ann.trainer = mp::ann_trainer_from_string(trainer);
        settings.ann.restarts = restarts;
        settings.ann.max_iterations = max_iterations;
        settings.ann.seed = seed;
        settings.ann.validate();
        settings.linear.validate();
        const auto k = mp::predictor_kind_from_string(kind);
        require(k != mp::PredictorKind::Optimal,
                "kind: 'optimal' is derived from a sea state (mla predict train), not trained here");
        const sea::Scene scene = sea::reference_scene();
        std::unique_ptr<mp::Predictor> p;
        {
          py::gil_scoped_release release;
          p = mp::train_predictor(k, data, shape, settings, scene);
        }
        return std::shared_ptr<mp::Predictor>(std::move(p));
      },
      py::arg("kind"), py::arg("data"), py::arg("tn_s") = mp::kThesisTnS,
      py::arg("input_samples") = mp::PredictorShape{}.input_samples,
      py::arg("horizon_steps") = mp::PredictorShape{}.horizon_steps,
      py::arg("ridge_lambda") = mp::LinearTrainingOptions{}.ridge_lambda, py::arg("hidden") = 0,
      py::arg("trainer") = "auto", py::arg("restarts") = mp::AnnTrainingOptions{}.restarts,
      py::arg("max_iterations") = 0, py::arg("seed") = std::uint64_t{1},
      "Trains a predictor (persistence, linear, linear-dof, ann1, ann6) on a MotionSeries, as "
      "`mla predict train` does (same defaults). The GIL is released.");
  m.def(
      "evaluate",
      [](mp::Predictor& p, const mp::MotionSeries& inputs, const mp::MotionSeries* truth) {
        mp::Metrics metrics;
        {
          py::gil_scoped_release release;
          metrics = mp::evaluate(p, inputs, truth ? *truth : mp::MotionSeries{});
        }
        return json_to_python(mp::to_json(metrics));
      },
      py::arg("predictor"), py::arg("inputs"), py::arg("truth") = nullptr,
      "The error statistics of `mla predict eval` (metrics.json as a dict): per DoF and step, "
      "mean, std, max_abs, rmse, nrmse (eqs. 5.15-5.17).");
}

void bind_plan(py::module_& m) {
  py::class_<plan::PlannerOptions>(m, "PlannerOptions", "Options of the predictive planner.")
      .def(py::init<>())
      .def_readwrite("horizon", &plan::PlannerOptions::horizon, "H (planning periods).")
      .def_readwrite("planning_period_s", &plan::PlannerOptions::planning_period_s, "T_p [s].")
      .def_readwrite("lambda_", &plan::PlannerOptions::lambda, "Weight of (u - w)^2 (eq. 5.4).")
      .def_readwrite("max_iterations", &plan::PlannerOptions::max_iterations)
      .def_readwrite("max_solve_s", &plan::PlannerOptions::max_solve_s,
                     "Wall-time cap per solve [s] (large: deterministic).")
      .def_readwrite("terminal_weight", &plan::PlannerOptions::terminal_weight)
      .def_readwrite("setpoint_min", &plan::PlannerOptions::setpoint_min)
      .def_readwrite("setpoint_max", &plan::PlannerOptions::setpoint_max)
      .def("validate", &plan::PlannerOptions::validate);

  py::class_<plan::PredictivePlanner>(
      m, "PredictivePlanner",
      "Model predictive planning through the jerk-limited generator (eqs. 5.4-5.7).")
      .def(py::init<const plan::PlannerOptions&>(), py::arg("options"))
      .def(
          "plan",
          [](plan::PredictivePlanner& p, const std::array<double, 3>& state,
             const std::array<double, 4>& limits, const std::vector<double>& reference) {
            require(static_cast<int>(reference.size()) >= p.options().horizon,
                    "reference: expected at least H = " + std::to_string(p.options().horizon) +
                        " values, got " + std::to_string(reference.size()));
            const plan::PlanResult r =
                p.plan({state[0], state[1], state[2]}, {limits[0], limits[1], limits[2], limits[3]},
                       reference);
            py::dict d;
            d["setpoint"] = r.setpoint;
            d["outcome"] = std::string(plan::to_string(r.outcome));
            d["iterations"] = r.iterations;
            d["cost"] = r.cost;
            d["cost_shifted"] = r.cost_shifted;
            return d;
          },
          py::arg("state"), py::arg("limits"), py::arg("reference"),
          "One planning step from the generator state (p, v, a) with limits (v_max, a_max, "
          "d_max, j_max) for the reference w_{k+1..k+H}: dict setpoint, outcome, iterations, "
          "cost, cost_shifted.")
      .def(
          "predict",
          [](const plan::PredictivePlanner& p, const std::array<double, 3>& state,
             const std::array<double, 4>& limits, const std::vector<double>& setpoints) {
            std::vector<double> positions(setpoints.size());
            if (!p.predict({state[0], state[1], state[2]}, {limits[0], limits[1], limits[2], limits[3]},
                           setpoints, positions)) {
              throw std::invalid_argument("predict: the generator refused the inputs");
            }
            return to_array(positions);
          },
          py::arg("state"), py::arg("limits"), py::arg("setpoints"),
          "The generator's positions after each planning period for the set-points (eq. 5.6).")
      .def("reset", &plan::PredictivePlanner::reset)
      .def_property_readonly("last_plan", [](const plan::PredictivePlanner& p) { return to_array(p.last_plan()); })
      .def_property_readonly("fallbacks", &plan::PredictivePlanner::fallbacks);
}

}  // namespace mla::python
