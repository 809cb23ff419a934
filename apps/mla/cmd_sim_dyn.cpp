// `mla dyn`: the arm dynamics on the moving FLNG deck (docs/dyn.md).
//   mla dyn rnea  --arm NAME | --arm-file F --q=DEG,... --qd=DEG/S,... --qdd=DEG/S2,...
//                 [--base-omega=WX,WY,WZ] [--base-omegadot=...] [--base-accel=AX,AY,AZ]
//                 [--gravity=GX,GY,GZ]                      -> {"arm", "coordinates", "tau"}
//   mla dyn split (the same, --qdd optional)                  -> {"arm", "coordinates", "M", "V",
//                                                                 "G", "B"[, "tau"]}
//   mla dyn study --scenario NAME|FILE [--arm dcma|olaf] --out DIR [--duration S] [--seed N]
//                 [--planner P] [--hold-joints] [--step S]    -> the files and the summary
// Angles in degrees at this edge (as `mla kin`), base vectors in R_0 in rad/s, rad/s^2, m/s^2,
// torques in N m. JSON on standard output; every error as {"error": "..."}, status 1.
#include <array>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "cli_flags.hpp"
#include "command_registry.hpp"
#include "mla/dyn/arms.hpp"
#include "mla/kin/arm_file.hpp"
#include "mla/sim/dynamics_study.hpp"
#include "mla/sim/scenario_file.hpp"

namespace {

using json = nlohmann::ordered_json;
namespace dyn = mla::dyn;
namespace kin = mla::kin;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct DynArgs {
  std::string arm;
  std::string arm_file;
  std::vector<double> q_deg, qd_deg_s, qdd_deg_s2;
  std::vector<double> base_omega, base_omega_dot, base_accel, gravity;
  // study
  std::string scenario;
  std::string out = "results/dyn";
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
  std::string planner = "predictive";
  bool hold_joints = false;
  double step_s = 0.005;
};

int print_error(const std::string& message) {
  std::cout << json{{"error", message}}.dump() << "\n";
  return 1;
}

dyn::Multibody load_multibody(const DynArgs& a) {
  if (!a.arm_file.empty() && !a.arm.empty()) {
    throw std::invalid_argument("give either --arm or --arm-file, not both");
  }
  if (a.arm_file.empty() && a.arm.empty()) {
    throw std::invalid_argument("give --arm NAME (dcma, olaf, iiwa) or --arm-file PATH");
  }
  const kin::AnyArmModel any =
      a.arm_file.empty() ? kin::load_builtin_arm(a.arm) : kin::load_arm_file(a.arm_file);
  if (const auto* m = std::get_if<kin::ArmModel>(&any)) return dyn::loading_arm_multibody(*m);
  return dyn::serial_multibody(std::get<kin::SerialArmModel>(any));
}

std::string names_of(const dyn::Multibody& m) {
  std::string s;
  for (int k = 0; k < m.coordinate_count; ++k) {
    s += (k ? ", " : "") + m.coordinate_names[static_cast<std::size_t>(k)];
  }
  return s;
}

// The values of `flag` (degrees-based) in radians, one per coordinate.
dyn::Coordinates coordinates(const std::vector<double>& v, const std::string& flag,
                             const std::string& unit, const dyn::Multibody& m) {
  if (static_cast<int>(v.size()) != m.coordinate_count) {
    throw std::invalid_argument(flag + ": expected " + std::to_string(m.coordinate_count) +
                                " values (" + names_of(m) + ") in " + unit + ", got " +
                                std::to_string(v.size()));
  }
  dyn::Coordinates c(m.coordinate_count);
  for (int k = 0; k < m.coordinate_count; ++k) c[k] = v[static_cast<std::size_t>(k)] * kDeg;
  return c;
}

// A base vector in R_0 (absent: `fallback`).
Eigen::Vector3d vector3(const std::vector<double>& v, const std::string& flag,
                        const std::string& what, const Eigen::Vector3d& fallback) {
  if (v.empty()) return fallback;
  if (v.size() != 3) {
    throw std::invalid_argument(flag + ": expected 3 values (" + what + "), got " +
                                std::to_string(v.size()));
  }
  return {v[0], v[1], v[2]};
}

dyn::BaseMotion base_motion(const DynArgs& a) {
  dyn::BaseMotion b;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  b.omega_rad_s = vector3(a.base_omega, "--base-omega", "WX,WY,WZ in rad/s, in R_0", zero);
  b.omega_dot_rad_s2 =
      vector3(a.base_omega_dot, "--base-omegadot", "in rad/s^2, in R_0", zero);
  b.origin_accel_m_s2 = vector3(a.base_accel, "--base-accel", "AX,AY,AZ in m/s^2, in R_0", zero);
  b.gravity_m_s2 = vector3(a.gravity, "--gravity", "GX,GY,GZ in m/s^2, in R_0", b.gravity_m_s2);
  return b;
}

json vector_json(const dyn::Coordinates& v) {
  json j = json::array();
  for (int k = 0; k < v.size(); ++k) j.push_back(v[k]);
  return j;
}

json header(const dyn::Multibody& m) {
  json names = json::array();
  for (int k = 0; k < m.coordinate_count; ++k)
    names.push_back(m.coordinate_names[static_cast<std::size_t>(k)]);
  return {{"arm", m.name}, {"coordinates", names}};
}

int run_rnea(const DynArgs& a, bool with_split) {
  const dyn::Multibody m = load_multibody(a);
  const dyn::Coordinates q = coordinates(a.q_deg, "--q", "degrees", m);
  const dyn::Coordinates qd = coordinates(a.qd_deg_s, "--qd", "deg/s", m);
  const std::optional<dyn::Coordinates> qdd =
      with_split && a.qdd_deg_s2.empty()
          ? std::nullopt
          : std::optional(coordinates(a.qdd_deg_s2, "--qdd", "deg/s^2", m));
  const dyn::BaseMotion base = base_motion(a);
  json out = header(m);
  if (!with_split) {
    out["tau"] = vector_json(dyn::rnea(m, q, qd, *qdd, base));
  } else {
    const dyn::DynamicsSplit s = dyn::split(m, q, qd, base);
    json M = json::array();
    for (int r = 0; r < s.M.rows(); ++r) {
      json row = json::array();
      for (int c = 0; c < s.M.cols(); ++c) row.push_back(s.M(r, c));
      M.push_back(row);
    }
    out["M"] = M;
    out["V"] = vector_json(s.V);
    out["G"] = vector_json(s.G);
    out["B"] = vector_json(s.B);
    if (qdd) out["tau"] = vector_json(s.M * *qdd + s.V + s.G + s.B);
  }
  // Every output finite (the inputs are; a model could still be degenerate).
  for (const char* key : {"tau", "V", "G", "B"}) {
    if (!out.contains(key)) continue;
    for (const auto& x : out[key]) {
      if (!std::isfinite(x.get<double>()))
        throw std::runtime_error(std::string("non-finite ") + key + " for these inputs");
    }
  }
  std::cout << out.dump(2) << "\n";
  return 0;
}

int run_study(const DynArgs& a) {
  if (!a.arm_file.empty()) {
    throw std::invalid_argument("--arm-file: the study runs a built-in arm (the pursuit's "
                                "kinematics); give --arm dcma or olaf, or nothing");
  }
  if (a.scenario.empty()) throw std::invalid_argument("--scenario: missing (a built-in name or a file)");
  mla::sim::PursuitScenario scenario =
      mla::sim::load_pursuit_scenario(a.scenario, a.seed, mla::cli::default_data_dir());
  if (!a.arm.empty() && a.arm != scenario.arm) {
    throw std::invalid_argument("--arm " + a.arm + ": the scenario '" + scenario.name +
                                "' is for the " + scenario.arm);
  }
  if (a.duration_s) scenario.duration_s = *a.duration_s;
  scenario.validate();
  mla::sim::DynamicsStudyOptions options;
  options.planner = mla::sim::planner_kind_from_string(a.planner);
  options.hold_joints = a.hold_joints;
  options.max_step_s = a.step_s;
  try {
    options.validate(scenario);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + " (--step, --duration)");
  }
  mla::cli::prepare_output("--out", a.out);
  const mla::sim::DynamicsStudyResult r = mla::sim::run_dynamics_study(scenario, options);
  json files = json::array();
  for (const auto& p : mla::sim::write_dynamics_study(r, a.out)) files.push_back(p.string());
  json out;
  out["files"] = files;
  out["summary"] = json::parse(mla::sim::dynamics_study_summary_json(r));
  std::cout << out.dump(2) << "\n";
  return 0;
}

void add_state_options(CLI::App* sub, const std::shared_ptr<DynArgs>& a, bool qdd_required) {
  using mla::cli::add_numbers;
  sub->add_option("--arm", a->arm, "built-in arm: dcma, olaf or iiwa");
  sub->add_option("--arm-file", a->arm_file, "arm file with inertial data (docs/dyn.md)");
  sub->footer(
      "Coordinates, comma-separated (--q=-10,40,30,0,0): a loading arm has five, phi, alpha, "
      "beta, theta_deck, gamma -- the readings of `mla kin` with theta replaced by theta_deck, "
      "the Style 80 from the downward deck normal in the arm plane (free: its tau is the torque "
      "that would hold it); a serial robot has its DH joints. Torques in N m.");
  add_numbers(*sub, "--q", a->q_deg, {-360.0, 360.0}, "coordinates [deg]")->required();
  add_numbers(*sub, "--qd", a->qd_deg_s, {-1e4, 1e4}, "rates [deg/s]")->required();
  CLI::Option* qdd = add_numbers(*sub, "--qdd", a->qdd_deg_s2, {-1e6, 1e6},
                                 qdd_required ? "accelerations [deg/s^2]"
                                              : "accelerations [deg/s^2] (optional: adds tau = "
                                                "M qdd + V + G + B)");
  if (qdd_required) qdd->required();
  add_numbers(*sub, "--base-omega", a->base_omega, {-10.0, 10.0},
              "angular velocity of R_0 [rad/s] in R_0 (default 0,0,0)");
  add_numbers(*sub, "--base-omegadot", a->base_omega_dot, {-100.0, 100.0},
              "angular acceleration of R_0 [rad/s^2] in R_0 (default 0,0,0)");
  add_numbers(*sub, "--base-accel", a->base_accel, {-1000.0, 1000.0},
              "acceleration of the origin of R_0 [m/s^2] in R_0 (default 0,0,0)");
  add_numbers(*sub, "--gravity", a->gravity, {-100.0, 100.0},
              "gravity in R_0 [m/s^2] (default 0,0,-9.81)");
}

mla::cli::CommandRegistration reg{
    "dyn",
    "arm dynamics on the moving deck (thesis Sec. 3.3.3): rnea, split, the torque study",
    [](CLI::App& app) {
      auto a = std::make_shared<DynArgs>();
      app.require_subcommand(1);
      CLI::App* rnea = app.add_subcommand(
          "rnea", "joint torques [N m] by recursive Newton-Euler on the moving base R_0");
      add_state_options(rnea, a, true);
      CLI::App* split = app.add_subcommand(
          "split", "the split tau = M qdd + V + G + B (thesis eq. 3.8), each term by its own pass");
      add_state_options(split, a, false);
      CLI::App* study = app.add_subcommand(
          "study", "the joint torques of a pursuit on the moving deck, their split, spectra and "
                   "figures (thesis Sec. 3.3.3.2, Fig. 3.18-3.20)");
      std::string names;
      for (const auto& n : mla::sim::builtin_pursuit_scenario_names()) names += " " + n;
      study->add_option("--scenario", a->scenario,
                        "built-in pursuit scenario (" + names.substr(1) +
                            ") or a pursuit scenario file (docs/sim.md)")
          ->required();
      study->add_option("--arm", a->arm, "dcma or olaf: must be the scenario's (a check)");
      study->add_option("--arm-file", a->arm_file, "refused: the study runs a built-in arm");
      study->add_option("--out", a->out, "output folder")->capture_default_str();
      mla::cli::add_number(*study, "--duration", a->duration_s, {1.0, 1e6},
                           "simulated time [s] (default: the scenario's)");
      mla::cli::add_seed(*study, "--seed", a->seed, "seed of the sea state (default: the scenario's)");
      study->add_option("--planner", a->planner, "reactive, feedforward or predictive (oracle reference)")
          ->check(CLI::IsMember({"reactive", "feedforward", "predictive"}))
          ->capture_default_str();
      study->add_flag("--hold-joints", a->hold_joints,
                      "hold the arm at its first target instead of pursuing (thesis Fig. 3.18)");
      mla::cli::add_number(*study, "--step", a->step_s, {1e-5, 1.0},
                           "largest RK4 step of the free Style 80 [s] (at most T_e)");
      return std::function<int()>([=]() -> int {
        try {
          if (rnea->parsed()) return run_rnea(*a, false);
          if (split->parsed()) return run_rnea(*a, true);
          if (study->parsed()) return run_study(*a);
        } catch (const std::exception& e) {
          return print_error(e.what());
        }
        return 1;
      });
    }};

}  // namespace
