// `mla pursuit`: the pursuit simulation of thesis Ch. 5 (docs/sim.md).
//   mla pursuit --scenario NAME|FILE --planner reactive|feedforward|predictive
//               --reference oracle|predicted [--seed N] [--joints hydraulic|ideal] --out DIR
// Every flag overrides the scenario (the seed too); flags that need --reference predicted are
// refused without it. The output folder is prepared before the simulation.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include "cli_flags.hpp"
#include "command_registry.hpp"
#include "mla/sim/pose_prediction.hpp"
#include "mla/sim/pursuit.hpp"
#include "mla/sim/pursuit_report.hpp"
#include "mla/sim/scenario_file.hpp"

namespace {

using mla::cli::round_for_console;

struct PursuitArgs {
  std::string scenario = "olaf-sine";
  std::string planner = "predictive";
  std::string reference = "oracle";
  std::optional<std::uint64_t> seed;  // absent: the scenario's
  std::string out = "results/pursuit";
  std::optional<double> duration_s;
  std::optional<int> horizon;
  std::optional<int> planning_steps;
  std::string predictor = "linear";
  std::string model;
  std::string joints;  // empty: the scenario's
};

mla::cli::CommandRegistration reg{
    "pursuit",
    "pursuit simulation (thesis Ch. 5): reactive, feedforward or predictive planning of the "
    "joints following the manifold",
    [](CLI::App& app) {
      auto a = std::make_shared<PursuitArgs>();
      std::string names;
      for (const auto& n : mla::sim::builtin_pursuit_scenario_names()) names += " " + n;
      app.add_option("--scenario", a->scenario,
                     "built-in scenario (" + names.substr(1) + ") or a pursuit scenario file")
          ->capture_default_str();
      app.add_option("--planner", a->planner, "reactive, feedforward or predictive")
          ->check(CLI::IsMember({"reactive", "feedforward", "predictive"}))
          ->capture_default_str();
      app.add_option("--reference", a->reference,
                     "oracle (the perfect future), persistence (the last measured pose held) or "
                     "predicted (the prediction module)")
          ->check(CLI::IsMember({"oracle", "persistence", "predicted"}))
          ->capture_default_str();
      mla::cli::add_seed(app, "--seed", a->seed,
                         "seed of the random parts (sea state); overrides the file's (default: "
                         "the file's, else 1)");
      // The ranges of the scenario-file keys duration_s, planning.horizon, planning.steps.
      mla::cli::add_number(app, "--duration", a->duration_s, {1.0, 1e6},
                           "simulated time [s] (default: the scenario's)");
      mla::cli::add_integer(app, "--horizon", a->horizon, 1, 32,
                            "planning horizon H (default: the scenario's)");
      mla::cli::add_integer(app, "--steps", a->planning_steps, 1, 1000,
                            "planning period T_p in controller periods (default: the scenario's)");
      CLI::Option* predictor =
          app.add_option("--predictor", a->predictor,
                         "with --reference predicted: persistence, linear, linear-dof, ann1 or "
                         "ann6, trained on an independent 126 min record of the scenario's sea "
                         "(seed + 1000), or of its sine motion, at T_n = 0.8 s Froude-scaled")
              ->check(CLI::IsMember({"persistence", "linear", "linear-dof", "ann1", "ann6"}))
              ->capture_default_str();
      CLI::Option* model = app.add_option(
          "--model", a->model,
          "with --reference predicted: a model file written by `mla predict train` instead of "
          "--predictor");
      model->excludes(predictor);
      app.add_option("--joints", a->joints,
                     "hydraulic (the thesis' joint controllers on the hydraulic plant) or ideal "
                     "(q = q_ref); default: the scenario's (hydraulic unless it says)")
          ->check(CLI::IsMember({"hydraulic", "ideal"}));
      app.add_option("--out", a->out, "output folder")->capture_default_str();
      return std::function<int()>([a, predictor, model]() -> int {
        if (a->reference != "predicted") {
          for (const CLI::Option* o : {predictor, model}) {
            if (o->count() > 0) {
              std::cerr << "mla pursuit: " << o->get_name()
                        << " applies only with --reference predicted\n";
              return 2;
            }
          }
        }
        mla::cli::prepare_output("--out", a->out);
        mla::sim::PursuitScenario scenario;
        try {  // a bad scenario is a usage error (status 2), as for `mla run`
          scenario =
              mla::sim::load_pursuit_scenario(a->scenario, a->seed, mla::cli::default_data_dir());
          if (a->duration_s) scenario.duration_s = *a->duration_s;
          if (!a->joints.empty()) scenario.joints = mla::sim::joint_kind_from_string(a->joints);
          if (a->horizon) scenario.planner.horizon = *a->horizon;
          if (a->planning_steps) {
            scenario.planner.planning_period_s = *a->planning_steps * scenario.controller_period_s;
          }
          scenario.validate();
        } catch (const std::invalid_argument& e) {
          std::cerr << "mla pursuit: " << e.what() << '\n';
          return 2;
        }
        const auto planner = mla::sim::planner_kind_from_string(a->planner);
        const auto reference = mla::sim::reference_kind_from_string(a->reference);
        std::unique_ptr<mla::sim::PosePrediction> prediction;
        if (reference == mla::sim::ReferenceKind::Predicted) {
          prediction = std::make_unique<mla::sim::PosePrediction>(mla::sim::simulation_predictor(
              a->model, a->predictor, scenario.arm_model().scale, scenario.scene.get(),
              *scenario.motion, scenario.seed, 0.0));  // the pursuit feeds it the true poses
        }
        const mla::sim::PursuitResult result =
            mla::sim::run_pursuit(scenario, planner, reference, prediction.get());
        for (const auto& path : mla::sim::write_pursuit_outputs(result, scenario.seed, a->out)) {
          std::cout << path.string() << '\n';
        }
        const auto& m = result.metrics;
        std::cout << "x_err max " << round_for_console(1e3 * m.x_err_max_m, 2) << " mm, rms "
                  << round_for_console(1e3 * m.x_err_rms_m, 2) << " mm (tolerance "
                  << round_for_console(1e3 * m.tolerance_m, 2) << " mm), limit violations "
                  << m.limit_violations << ", fallbacks " << m.fallbacks << '\n';
        double tracking = 0.0;
        for (double e : m.joint_tracking_err_max_rad) tracking = std::max(tracking, e);
        std::cout << mla::sim::to_string(scenario.joints) << " joints: tracking error max "
                  << round_for_console(tracking * 180.0 / 3.141592653589793, 3) << " deg\n";
        // Why an error is large: a ratio above 1 is a target no joint within its limits follows.
        const auto& d = m.target_demand;
        std::cout << "target demand (max |derivative| / limit, v a j):";
        for (int k = 0; k < 4; ++k) {
          std::cout << ' ' << mla::sim::kActuatedJointNames[k] << ' '
                    << round_for_console(d.velocity_ratio[k], 2) << ' '
                    << round_for_console(d.acceleration_ratio[k], 2) << ' '
                    << round_for_console(d.jerk_ratio[k], 2) << ';';
        }
        std::cout << " within limits "
                  << round_for_console(100.0 * d.within_limits_fraction, 3) << " % of the time\n"
                  << "joint error lower bound (any motion within v_max) [deg]:";
        for (int k = 0; k < 4; ++k) {
          std::cout << ' ' << mla::sim::kActuatedJointNames[k] << ' '
                    << round_for_console(d.error_lower_bound_rad[k] * 180.0 / std::numbers::pi, 2);
        }
        std::cout << '\n';
        return 0;
      });
    }};

}  // namespace
