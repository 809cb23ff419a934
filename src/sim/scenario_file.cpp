#include "mla/sim/scenario_file.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <initializer_list>
#include <numbers>
#include <stdexcept>

#include "builtin_scenario_files.hpp"
#include "mla/core/files.hpp"
#include "mla/core/parse.hpp"
#include "mla/core/yaml_reader.hpp"
#include "mla/kin/arm_file.hpp"
#include "mla/predict/predictor.hpp"
#include "mla/sea/scene.hpp"
#include "mla/sea/vessel_file.hpp"

namespace mla::sim {
namespace {

using core::YamlMap;
using Keys = std::vector<std::string>;

constexpr double kDeg = std::numbers::pi / 180.0;
// A `base` chain longer than this is a cycle (the shipped ones are at most two deep).
constexpr int kMaxBaseDepth = 8;

std::string joined(const Keys& keys) {
  std::string list;
  for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
  return list;
}

bool contains(const Keys& keys, const std::string& key) {
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

// The keys present in a mapping (none when it is not one).
Keys present_keys(const YAML::Node& node) {
  Keys keys;
  if (node.IsMap()) {
    for (const auto& kv : node) {
      if (kv.first.IsScalar()) keys.push_back(kv.first.Scalar());
    }
  }
  return keys;
}

// The `type` of a mapping whose keys depend on it (a motion, a fault): one of `choices`.
std::string variant_type(const YAML::Node& node, const std::string& path,
                         const std::string& source, const Keys& choices) {
  const YamlMap any(node, path, source, present_keys(node));  // a mapping, no duplicate key
  if (!any.has("type")) any.fail("type", "missing (expected one of " + joined(choices) + ")");
  const std::string type = any.text("type");
  if (!contains(choices, type)) {
    any.fail_at(any.node("type"), any.full("type"),
                "expected one of " + joined(choices) + ", got '" + core::printable(type) + "'");
  }
  return type;
}

// The mapping of one variant, with its own keys `own`: a key of another variant (`all`) does
// not apply to this one ("motion.hs_m: does not apply to a sine motion"), any other key is
// unknown; both errors list the keys of this variant.
YamlMap variant_map(const YAML::Node& node, const std::string& path, const std::string& source,
                    const std::string& what, const Keys& own, const Keys& all) {
  const YamlMap any(node, path, source, present_keys(node));
  for (const auto& key : present_keys(node)) {
    if (contains(own, key)) continue;
    any.fail(key, (contains(all, key) ? "does not apply to " : "is not a known key of ") + what +
                      " (its keys: " + joined(own) + ")");
  }
  return YamlMap(node, path, source, own);
}

// ---- files named by a scenario -------------------------------------------------------------

constexpr std::string_view kBuiltinSuffix = " (built-in)";

bool is_builtin_source(const std::string& source) {
  return source.size() >= kBuiltinSuffix.size() &&
         source.compare(source.size() - kBuiltinSuffix.size(), kBuiltinSuffix.size(),
                        kBuiltinSuffix) == 0;
}

// The file a scenario names with `key` (arm_file, flng, lngc): relative to the scenario's
// folder. A built-in scenario has no folder: it names no file.
std::filesystem::path named_file(const YamlMap& m, const std::string& key) {
  const std::string text = m.text(key);
  if (text.empty()) m.fail(key, "expected a file, got ''");
  if (is_builtin_source(m.source())) {
    m.fail(key, "a built-in scenario cannot name a file, got '" + core::printable(text, 200) + "'");
  }
  const std::filesystem::path path(text);
  if (path.is_absolute()) return path;
  return std::filesystem::path(m.source()).parent_path() / path;
}

// ---- motion --------------------------------------------------------------------------------

const Keys kSineKeys = {"type", "amplitude_y_m", "amplitude_z_m", "frequency_y_hz",
                        "frequency_z_hz"};
const Keys kSeaKeys = {"type",   "hs_m",        "period_s",   "period_kind", "gamma",
                       "direction_deg", "spreading_s", "directions", "swell",       "scale",
                       "vessels", "flng",        "lngc",       "layout"};
// The second wave system of a bimodal sea (`swell:`), with the motion's own sea-state keys.
const Keys kSwellKeys = {"hs_m",  "period_s",      "period_kind",
                         "gamma", "direction_deg", "spreading_s"};
// The side-by-side mooring of two vessel files (sea::SideBySideParameters); the arm foot and
// manifold coordinates may be given by the vessel files instead.
const Keys kLayoutKeys = {"fender_gap_m",       "lngc_heading_deg",   "lngc_x_offset_m",
                          "arm_foot_x_m",       "arm_foot_inboard_m", "arm_foot_height_m",
                          "manifold_x_m",       "manifold_inboard_m", "manifold_height_m"};

// A motion as read from a file; the ManifoldMotion is made once the scenario's arm and seed
// are final (a seed override rebuilds the sea with it).
struct MotionSpec {
  bool is_sea = false;
  SineMotionParameters sine;
  // Full or Froude-scaled; with the reference vessels the manifold is not yet placed (it is
  // put at the centre of the arm's flanging area), with vessel files the layout places it.
  std::optional<sea::Scene> scene;
  std::optional<sea::VesselFile> flng_file, lngc_file;  // the vessel files, when given
};

// One coordinate of the arm foot or of the manifold: from the vessel file or from the layout,
// in exactly one of them.
void layout_coordinate(const YamlMap& layout, const std::string& key,
                       const std::optional<double>& from_file, const std::string& file,
                       double lo, double hi, double& value) {
  if (from_file && layout.has(key)) {
    layout.fail(key, "is given by the vessel file " + file + " too (give it in one place)");
  }
  if (from_file) {
    value = *from_file;
    return;
  }
  if (!layout.has(key)) layout.fail(key, "missing (give it here or in the vessel file " + file + ")");
  value = layout.number(key, lo, hi);
}

// `flng: FILE`, `lngc: FILE` and `layout: {...}`: the scene of two vessel files.
sea::Scene file_scene(const YamlMap& m, const std::filesystem::path& data_dir, MotionSpec& spec) {
  if (m.has("vessels")) {
    m.fail("vessels", "give vessels (the reference vessels) or flng, lngc and layout (vessel "
                      "files), not both");
  }
  for (const char* key : {"flng", "lngc", "layout"}) {
    if (!m.has(key)) {
      m.fail(key, "missing (vessel files need flng, lngc and layout: docs/sea.md)");
    }
  }
  const auto load = [&](const std::string& key, sea::VesselRole role) {
    const std::filesystem::path path = named_file(m, key);
    try {
      return sea::load_vessel_file(path, role, data_dir);
    } catch (const std::exception& e) {
      m.fail(key, e.what());
    }
  };
  spec.flng_file.emplace(load("flng", sea::VesselRole::Flng));
  spec.lngc_file.emplace(load("lngc", sea::VesselRole::Lngc));
  const sea::VesselFile& flng = *spec.flng_file;
  const sea::VesselFile& lngc = *spec.lngc_file;
  const YamlMap l = m.map("layout", kLayoutKeys);
  sea::SideBySideParameters p;
  p.fender_gap_m = l.number("fender_gap_m", 0.0, 100.0);
  p.lngc_heading_rad = 0.0;
  if (l.read("lngc_heading_deg", p.lngc_heading_rad, -180.0, 180.0)) p.lngc_heading_rad *= kDeg;
  p.lngc_x_offset_m = 0.0;
  l.read("lngc_x_offset_m", p.lngc_x_offset_m, -1000.0, 1000.0);
  layout_coordinate(l, "arm_foot_x_m", flng.point.x_m, flng.source, -500.0, 500.0, p.arm_foot_x_m);
  layout_coordinate(l, "arm_foot_inboard_m", flng.point.inboard_m, flng.source, 0.0,
                    flng.model.beam_m(), p.arm_foot_inboard_m);
  layout_coordinate(l, "arm_foot_height_m", flng.point.height_m, flng.source,
                    -flng.model.draft_m(), 200.0, p.arm_foot_height_m);
  layout_coordinate(l, "manifold_x_m", lngc.point.x_m, lngc.source, -500.0, 500.0, p.manifold_x_m);
  layout_coordinate(l, "manifold_inboard_m", lngc.point.inboard_m, lngc.source, 0.0,
                    lngc.model.beam_m(), p.manifold_inboard_m);
  layout_coordinate(l, "manifold_height_m", lngc.point.height_m, lngc.source,
                    -lngc.model.draft_m(), 200.0, p.manifold_height_m);
  try {
    return sea::file_scene(sea::SeaState::reference(), flng, lngc, p);
  } catch (const std::invalid_argument& e) {
    m.fail("layout", e.what());
  }
}

MotionSpec parse_motion(const YamlMap& top, const std::filesystem::path& data_dir) {
  const YAML::Node node = top.node("motion");
  const std::string path = top.full("motion");
  Keys all = kSineKeys;
  all.insert(all.end(), kSeaKeys.begin() + 1, kSeaKeys.end());
  const std::string type = variant_type(node, path, top.source(), {"sine", "sea"});
  MotionSpec spec;
  if (type == "sine") {
    const YamlMap m = variant_map(node, path, top.source(), "a sine motion", kSineKeys, all);
    SineMotionParameters& p = spec.sine;
    m.read("amplitude_y_m", p.amplitude_y_m, 0.0, 10.0);
    m.read("amplitude_z_m", p.amplitude_z_m, 0.0, 10.0);
    m.read("frequency_y_hz", p.frequency_y_hz, 0.0, 2.0);
    m.read("frequency_z_hz", p.frequency_z_hz, 0.0, 2.0);
    return spec;
  }
  const YamlMap m = variant_map(node, path, top.source(), "a sea motion", kSeaKeys, all);
  spec.is_sea = true;
  if (m.has("flng") || m.has("lngc") || m.has("layout")) {
    spec.scene.emplace(file_scene(m, data_dir, spec));
  } else {
    sea::VesselModelSource vessels = sea::VesselModelSource::Parametric;
    if (m.has("vessels")) {
      vessels = sea::vessel_model_source_from_string(m.choice("vessels", {"parametric", "wamit"}));
    }
    try {
      spec.scene.emplace(sea::reference_scene(vessels, data_dir));
    } catch (const std::exception& e) {  // missing WAMIT data
      m.fail("vessels", e.what());
    }
  }
  // The sea-state keys of the motion and of its swell (ranges: mla/sea/spectrum.hpp).
  int directions = sea::kDefaultDirections;
  m.read("directions", directions, sea::kDirectionsMin, sea::kDirectionsMax);
  const auto read_sea_state = [directions](const YamlMap& y, sea::SeaState& s) {
    y.read("hs_m", s.hs_m, sea::kHsRangeM.lo, sea::kHsRangeM.hi);
    y.read("period_s", s.period_s, sea::kPeriodRangeS.lo, sea::kPeriodRangeS.hi);
    if (y.has("period_kind")) {
      s.period_kind = sea::period_kind_from_string(y.choice("period_kind", {"tp", "tz", "t1"}));
    }
    double gamma = 1.0;
    if (y.read("gamma", gamma, sea::kGammaRange.lo, sea::kGammaRange.hi)) s.gamma = gamma;
    if (y.read("direction_deg", s.direction_rad, sea::kDirectionRangeDeg.lo,
               sea::kDirectionRangeDeg.hi)) {
      s.direction_rad *= kDeg;
    }
    double spreading_s = 0.0;
    if (y.read("spreading_s", spreading_s, sea::kSpreadingSRange.lo, sea::kSpreadingSRange.hi)) {
      s.spreading = sea::DirectionalSpreading{spreading_s, directions};
    }
  };
  sea::SeaState& s = spec.scene->sea;
  read_sea_state(m, s);
  if (m.has("swell")) {
    const YamlMap w = m.map("swell", kSwellKeys);
    for (const char* key : {"hs_m", "period_s", "direction_deg"}) {
      if (!w.has(key)) w.fail(key, "missing (a swell needs hs_m, period_s and direction_deg)");
    }
    sea::SeaState swell;
    swell.period_kind = sea::PeriodKind::Mean;  // as the motion's own period_kind
    read_sea_state(w, swell);
    spec.scene->swell = swell;
  }
  if (m.has("directions") && !s.spreading && !(spec.scene->swell && spec.scene->swell->spreading)) {
    m.fail("directions", "given without spreading_s: a long-crested sea has one direction");
  }
  double scale = 1.0;
  m.read("scale", scale, sea::kFroudeScaleRange.lo, sea::kFroudeScaleRange.hi);
  try {
    s.validate();
    if (spec.scene->swell) spec.scene->swell->validate();
  } catch (const std::invalid_argument& e) {
    top.fail("motion", e.what());
  }
  if (scale != 1.0) spec.scene.emplace(spec.scene->froude_scaled(1.0 / scale));
  return spec;
}

struct BuiltMotion {
  std::shared_ptr<const ManifoldMotion> motion;
  std::shared_ptr<const sea::Scene> scene;  // null for a sine motion
};

// The manifold of a sine motion and of the reference vessels rests at the centre of the arm's
// flanging area; vessel files and their layout place it themselves (validate() then checks it
// lies in the flanging area).
BuiltMotion build_motion(const MotionSpec& spec, const kin::ArmModel& arm, std::uint64_t seed) {
  Eigen::Isometry3d rest = Eigen::Isometry3d::Identity();
  rest.translation() = arm.flanging_area.center_m();
  if (!spec.is_sea) return {std::make_shared<SineManifoldMotion>(rest, spec.sine), nullptr};
  const sea::Scene scene =
      spec.flng_file ? *spec.scene : with_manifold_at(*spec.scene, rest.translation());
  return {std::make_shared<SeaManifoldMotion>(scene, sea::StreamingOptions{}, seed),
          std::make_shared<const sea::Scene>(scene)};
}

// ---- the parts both file kinds share ------------------------------------------------------

// `arm: dcma | olaf` (a built-in arm) or `arm_file: FILE` (any loading-arm file, relative to
// the scenario's folder; its distances and motion are then the file's or its base's, checked
// against the arm by validate()).
void read_arm(const YamlMap& top, bool has_base, std::string& arm,
              std::shared_ptr<const kin::ArmModel>& arm_file_model) {
  if (top.has("arm") && top.has("arm_file")) {
    top.fail("arm_file", "give arm (a built-in arm: dcma, olaf) or arm_file (an arm file), not "
                         "both");
  }
  if (top.has("arm_file")) {
    const std::filesystem::path path = named_file(top, "arm_file");
    kin::AnyArmModel any;
    try {
      any = kin::load_arm_file(path);
    } catch (const std::invalid_argument& e) {  // its own file, line and key
      top.fail("arm_file", e.what());
    }
    auto* loading = std::get_if<kin::ArmModel>(&any);
    if (loading == nullptr) {
      top.fail("arm_file", "'" + core::printable(path.string(), 200) +
                               "' is a serial robot, expected a loading arm (type: loading_arm)");
    }
    if (has_base) {
      const double base_scale =
          arm_file_model ? arm_file_model->scale : kin::load_builtin_loading_arm(arm).scale;
      if (loading->scale != base_scale) {
        // As with `arm`: the base's distances, tolerances and motion are sized for its arm.
        top.fail("arm_file", "is the arm '" + loading->name + "' of scale " +
                                 core::format_number(loading->scale) +
                                 ", but the base scenario is for the " + arm + " (scale " +
                                 core::format_number(base_scale) +
                                 "): start from a base of the same scale");
      }
    }
    arm = loading->name;
    arm_file_model = std::make_shared<const kin::ArmModel>(std::move(*loading));
    return;
  }
  if (!top.has("arm")) return;
  arm_file_model.reset();
  const std::string value = top.choice("arm", {"dcma", "olaf"});
  if (has_base && value != arm) {
    // The base's motion, distances, tolerances and planning are sized for its own arm.
    top.fail("arm", "is '" + value + "' but the base scenario is for the " + arm +
                        " (its distances, tolerances and motion are sized for it): start from a " +
                        value + " base");
  }
  arm = value;
}

// `joints: hydraulic | ideal` (both file kinds).
void read_joints(const YamlMap& top, JointKind& joints) {
  if (top.has("joints")) joints = joint_kind_from_string(top.choice("joints", {"hydraulic", "ideal"}));
}

// The planner's numeric settings of a `planning` section (both file kinds): `steps` is T_p in
// periods of the controller (the file's own controller_period_s, read before this section, or
// its base's).
void read_planner_settings(const YamlMap& p, plan::PlannerOptions& planner,
                           double controller_period_s) {
  p.read("horizon", planner.horizon, 1, 32);
  int steps = 0;
  if (p.read("steps", steps, 1, 1000)) planner.planning_period_s = steps * controller_period_s;
  p.read("lambda", planner.lambda, 0.0, 1e6);
  p.read("terminal_weight", planner.terminal_weight, 0.0, 1e6);
  p.read("max_iterations", planner.max_iterations, 0, 1000);
}

// A library validation error (ConnectionScenario::validate, ...) made to name the source.
template <class F>
void validated(const std::string& source, F&& validate) {
  try {
    validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
}

// The name of a scenario whose file gives none: the file's name without .yaml (not the base's,
// which would label the outputs as another scenario); `fallback` when `source` is no file name.
std::string default_name(const std::string& source, const std::string& fallback) {
  const std::filesystem::path path(source);
  const std::string extension = path.extension().string();
  if ((extension == ".yaml" || extension == ".yml") && !path.stem().empty()) {
    return path.stem().string();
  }
  return fallback;
}

std::string builtin_source(const std::string& folder, std::string_view name) {
  return folder + std::string(name) + ".yaml (built-in)";
}

// ---- connection files -----------------------------------------------------------------------

struct ConnectionDraft {
  ConnectionScenario s;
  std::optional<MotionSpec> motion;
};

// The fault kinds, in the order of FaultKind, with the keys each one has. Every fault starts at
// `at_s`, or `after_s` seconds after the procedure enters `phase`. A sensor fault lasts
// `duration_s` (absent: to the end of the run); an emergency stop is an instant.
struct FaultType {
  const char* name;
  bool lasts;          // has duration_s
  bool magnitude;      // has magnitude_m
  bool joint;          // has joint (phi, alpha, beta)
};
constexpr FaultType kFaultTypes[] = {
    {"total_station_dropout", true, false, false},
    {"total_station_outlier", true, true, false},
    {"imu_frozen", true, false, false},
    {"emergency_stop", false, false, false},
    {"valve_stuck", true, false, true},
};

Keys fault_keys(const FaultType& t) {
  Keys keys = {"type", "at_s", "phase", "after_s"};
  if (t.lasts) keys.emplace_back("duration_s");
  if (t.magnitude) keys.emplace_back("magnitude_m");
  if (t.joint) keys.emplace_back("joint");
  return keys;
}

Keys phase_names() {
  Keys phases;
  for (int p = 0; p < connect::kPhaseCount; ++p) {
    phases.emplace_back(connect::to_string(static_cast<connect::Phase>(p)));
  }
  return phases;
}

Fault parse_fault(const YAML::Node& node, const std::string& path, const std::string& source) {
  Keys types, all;
  for (const FaultType& t : kFaultTypes) {
    types.emplace_back(t.name);
    for (const auto& k : fault_keys(t)) {
      if (!contains(all, k)) all.push_back(k);
    }
  }
  const std::string type = variant_type(node, path, source, types);
  const auto index =
      static_cast<std::size_t>(std::find(types.begin(), types.end(), type) - types.begin());
  const FaultType& t = kFaultTypes[index];
  const YamlMap f = variant_map(node, path, source, "a fault of type " + type, fault_keys(t), all);
  Fault fault;
  fault.kind = static_cast<FaultKind>(index);
  // The trigger: a time, or a phase and a delay.
  if (f.has("at_s") == f.has("phase")) {
    f.fail(f.has("at_s") ? "phase" : "at_s", "give either at_s or phase (with after_s)");
  }
  if (!f.has("phase")) {
    if (f.has("after_s")) f.fail("after_s", "applies only with phase");
    fault.at_s = f.number("at_s", 0.0, 1e6);
  } else {
    const Keys phases = phase_names();
    fault.phase = f.text("phase");
    if (!contains(phases, fault.phase)) {
      f.fail_at(f.node("phase"), f.full("phase"),
                "expected one of " + joined(phases) + ", got '" + core::printable(fault.phase) +
                    "'");
    }
    f.read("after_s", fault.after_s, 0.0, 1e6);
  }
  if (t.lasts) f.read("duration_s", fault.duration_s, 1e-3, 1e6);  // absent: to the end
  if (t.magnitude) f.read("magnitude_m", fault.magnitude_m, -100.0, 100.0);
  if (t.joint) {
    const std::string j = f.choice("joint", {"phi", "alpha", "beta"});
    fault.joint = j == "phi" ? 0 : j == "alpha" ? 1 : 2;
  }
  return fault;
}

const Keys kConnectionKeys = {"name",     "description", "base",     "arm",     "arm_file",
                              "joints",   "deployment",  "seed",     "duration_s",
                              "controller_period_s",
                              "motion",   "planning",    "procedure", "sensors",
                              "operator", "faults"};

ConnectionDraft connection_draft(std::string_view text, const std::string& source,
                                 const std::filesystem::path& data_dir, int depth);

ConnectionDraft connection_base(const YamlMap& top, const std::filesystem::path& data_dir,
                                int depth) {
  ConnectionDraft d;
  if (!top.has("base")) return d;  // the library defaults
  const std::string base = top.text("base");
  const std::string_view text = builtin_connection_scenario_yaml(base);
  if (text.empty()) {
    top.fail_at(top.node("base"), "base",
                "expected a built-in scenario (" + joined(builtin_connection_scenario_names()) +
                    "), got '" + core::printable(base) + "'");
  }
  if (depth >= kMaxBaseDepth) top.fail("base", "the chain of bases is a cycle");
  return connection_draft(text, builtin_source("scenarios/", base == "default" ? "dcma-sine" : base),
                          data_dir, depth + 1);
}

ConnectionDraft connection_draft(std::string_view text, const std::string& source,
                                 const std::filesystem::path& data_dir, int depth) {
  const YAML::Node doc = core::parse_yaml(text, source);
  const YamlMap top(doc, "", source, kConnectionKeys);
  ConnectionDraft d = connection_base(top, data_dir, depth);
  ConnectionScenario& s = d.s;
  if (!top.read("name", s.name)) s.name = default_name(source, s.name);
  top.read("description", s.description);
  read_arm(top, top.has("base"), s.arm, s.arm_file_model);
  read_joints(top, s.joints);
  if (top.has("deployment")) {
    s.deployment = top.choice("deployment", {"safe_path", "direct"}) == "direct"
                       ? ConnectionScenario::Deployment::Direct
                       : ConnectionScenario::Deployment::SafePath;
  }
  top.read("seed", s.seed);
  top.read("duration_s", s.duration_s, 1.0, 1e6);
  top.read("controller_period_s", s.controller_period_s, 1e-4, 1.0);
  if (top.has("motion")) d.motion = parse_motion(top, data_dir);

  if (const auto p = top.optional_map("planning", {"planner", "reference", "predictor", "model",
                                                   "horizon", "steps", "lambda",
                                                   "terminal_weight", "max_iterations"})) {
    if (p->has("planner")) {
      s.planner_kind = planner_kind_from_string(
          p->choice("planner", {"reactive", "feedforward", "predictive"}));
    }
    if (p->has("reference")) {
      const std::string r = p->choice("reference", {"oracle", "persistence", "predicted"});
      s.reference = r == "oracle"        ? HorizonReference::Oracle
                    : r == "persistence" ? HorizonReference::Persistence
                                         : HorizonReference::Predicted;
    }
    if (p->has("predictor") && p->has("model")) {
      p->fail("model", "give predictor (trained on the scenario's motion) or model (a file), "
                       "not both");
    }
    for (const char* key : {"predictor", "model"}) {
      if (p->has(key) && s.reference != HorizonReference::Predicted) {
        p->fail(key, std::string("applies only with reference: predicted (the reference is ") +
                         to_string(s.reference) + ")");
      }
    }
    if (p->has("predictor")) {
      s.predictor_kind = p->choice("predictor", {"persistence", "linear", "linear-dof", "ann1",
                                                 "ann6"});
      (void)predict::predictor_kind_from_string(s.predictor_kind);  // the same names
      s.predictor_model.clear();
    }
    if (p->read("model", s.predictor_model)) {
      // Checked now rather than when the run reaches it (a relative path is from the current
      // folder, as when the run loads it).
      std::error_code ec;
      if (!std::filesystem::is_regular_file(s.predictor_model, ec)) {
        p->fail_at(p->node("model"), p->full("model"),
                   "expected a model file (mla predict train), got '" +
                       core::printable(s.predictor_model, 200) + "', which is not a file");
      }
    }
    read_planner_settings(*p, s.planner, s.controller_period_s);
  }
  if (const auto p = top.optional_map(
          "procedure", {"pursuit_distance_m", "final_distance_m", "distance_velocity_m_s",
                        "distance_acceleration_m_s2", "distance_jerk_m_s3", "reached_tolerance_m",
                        "reached_hold_s", "clamp_tolerance_m", "unclamp_time_s",
                        "error_warning_m", "error_stop_m", "speed_warning_m_s", "speed_stop_m_s",
                        "clearance_warning_m", "clearance_stop_m", "clearance_stops",
                        "clearance_retreats", "clearance_monitor",
                        "joint_margin_warning_deg", "joint_margin_stop_deg",
                        "joint_margin_release_deg", "timeout_deploying_s", "timeout_approach_s",
                        "timeout_flanging_s", "timeout_disconnecting_s", "timeout_returning_s",
                        "timeout_stopping_s"})) {
    connect::ProcedureOptions& o = s.procedure;
    p->read("pursuit_distance_m", o.pursuit_distance_m, 0.0, 20.0);
    p->read("final_distance_m", o.final_distance_m, 0.0, 5.0);
    p->read("distance_velocity_m_s", o.distance_limits.v_max, 1e-6, 10.0);
    if (p->read("distance_acceleration_m_s2", o.distance_limits.a_max, 1e-6, 10.0)) {
      o.distance_limits.d_max = o.distance_limits.a_max;
    }
    p->read("distance_jerk_m_s3", o.distance_limits.j_max, 1e-6, 100.0);
    p->read("reached_tolerance_m", o.reached_tolerance_m, 1e-6, 10.0);
    p->read("reached_hold_s", o.reached_hold_s, 0.0, 600.0);
    p->read("clamp_tolerance_m", o.clamp_tolerance_m, 1e-6, 10.0);
    p->read("unclamp_time_s", o.unclamp_time_s, 0.0, 600.0);
    p->read("error_warning_m", o.error_warning_m, 1e-6, 10.0);
    p->read("error_stop_m", o.error_stop_m, 1e-6, 10.0);
    p->read("speed_warning_m_s", o.speed_warning_m_s, 1e-6, 100.0);
    p->read("speed_stop_m_s", o.speed_stop_m_s, 1e-6, 100.0);
    p->read("clearance_warning_m", o.clearance_warning_m, 1e-6, 100.0);
    p->read("clearance_stop_m", o.clearance_stop_m, 1e-6, 100.0);
    p->read("clearance_stops", o.clearance_stops);
    p->read("clearance_retreats", o.clearance_retreats);
    if (p->has("clearance_monitor")) {
      o.clearance_conservative =
          p->choice("clearance_monitor", {"followed", "conservative"}) == "conservative";
    }
    if (p->read("joint_margin_warning_deg", o.joint_margin_warning_rad, 0.0, 90.0)) {
      o.joint_margin_warning_rad *= kDeg;
    }
    if (p->read("joint_margin_stop_deg", o.joint_margin_stop_rad, 0.0, 90.0)) {
      o.joint_margin_stop_rad *= kDeg;
    }
    if (p->read("joint_margin_release_deg", o.joint_margin_release_rad, 0.0, 90.0)) {
      o.joint_margin_release_rad *= kDeg;
    }
    p->read("timeout_deploying_s", o.timeouts.deploying_s, 0.001, 1e6);
    p->read("timeout_approach_s", o.timeouts.approach_s, 0.001, 1e6);
    p->read("timeout_flanging_s", o.timeouts.flanging_s, 0.001, 1e6);
    p->read("timeout_disconnecting_s", o.timeouts.disconnecting_s, 0.001, 1e6);
    p->read("timeout_returning_s", o.timeouts.returning_s, 0.001, 1e6);
    p->read("timeout_stopping_s", o.timeouts.stopping_s, 0.001, 1e6);
  }
  if (const auto sensors = top.optional_map("sensors", {"total_station", "imu"})) {
    if (const auto t = sensors->optional_map(
            "total_station",
            {"rate_hz", "latency_s", "noise_m", "noise_ppm", "timeout_s", "outlier_m"})) {
      SensorSpec& ts = s.total_station;
      t->read("rate_hz", ts.rate_hz, 0.01, 1000.0);
      t->read("latency_s", ts.latency_s, 0.0, 10.0);
      t->read("noise_m", ts.noise_m, 0.0, 1.0);
      t->read("noise_ppm", ts.noise_ppm, 0.0, 1000.0);
      t->read("timeout_s", ts.timeout_s, 0.0, 60.0);
      t->read("outlier_m", ts.outlier_m, 1e-6, 100.0);
    }
    if (const auto i = sensors->optional_map(
            "imu", {"rate_hz", "latency_s", "noise_deg", "timeout_s", "outlier_deg"})) {
      SensorSpec& imu = s.imu;
      i->read("rate_hz", imu.rate_hz, 0.01, 10000.0);
      i->read("latency_s", imu.latency_s, 0.0, 10.0);
      if (i->read("noise_deg", imu.noise_rad, 0.0, 10.0)) imu.noise_rad *= kDeg;
      i->read("timeout_s", imu.timeout_s, 0.0, 60.0);
      // The IMU's outlier threshold is an angle, kept in SensorSpec::outlier_m [rad].
      if (i->read("outlier_deg", imu.outlier_m, 1e-6, 180.0)) imu.outlier_m *= kDeg;
    }
  }
  if (const auto o = top.optional_map("operator", {"deploy_at_s", "approach_after_s",
                                                   "flange_at_heave_zero", "clamped_hold_s",
                                                   "resume_after_stop", "resume_delay_s"})) {
    OperatorScript& op = s.operator_script;
    o->read("deploy_at_s", op.deploy_at_s, 0.0, 1e6);
    o->read("approach_after_s", op.approach_after_s, 0.0, 1e6);
    o->read("flange_at_heave_zero", op.flange_at_heave_zero);
    o->read("clamped_hold_s", op.clamped_hold_s, -1.0, 1e6);
    o->read("resume_after_stop", op.resume_after_stop);
    o->read("resume_delay_s", op.resume_delay_s, 0.0, 1e6);
    if (o->has("resume_delay_s") && !op.resume_after_stop) {
      o->fail("resume_delay_s", "applies only with resume_after_stop: true");
    }
  }
  if (top.has("faults")) {
    const YAML::Node list = top.node("faults");
    if (!list.IsSequence()) {
      top.fail("faults", "expected a list of faults ({type: ..., at_s: ...}), got " +
                             (list.IsMap() ? std::string("a mapping")
                                           : "'" + core::printable(list.Scalar()) + "'"));
    }
    s.faults.clear();
    for (std::size_t i = 0; i < list.size(); ++i) {
      s.faults.push_back(parse_fault(list[i], "faults[" + std::to_string(i) + "]", source));
    }
  }
  return d;
}

// ---- pursuit files --------------------------------------------------------------------------

struct PursuitDraft {
  PursuitScenario s;
  std::optional<MotionSpec> motion;
};

// `description` is accepted for the reader of the file (the pursuit outputs do not show it).
const Keys kPursuitKeys = {"name",       "description", "base",     "arm",  "arm_file", "joints",
                           "seed",       "duration_s",  "warmup_s", "controller_period_s",
                           "pursuit_distance_m", "motion", "planning"};

PursuitDraft pursuit_draft(std::string_view text, const std::string& source,
                           const std::filesystem::path& data_dir, int depth) {
  const YAML::Node doc = core::parse_yaml(text, source);
  const YamlMap top(doc, "", source, kPursuitKeys);
  PursuitDraft d;
  if (top.has("base")) {
    const std::string base = top.text("base");
    const std::string_view base_text = builtin_pursuit_scenario_yaml(base);
    if (base_text.empty()) {
      top.fail_at(top.node("base"), "base",
                  "expected a built-in pursuit scenario (" +
                      joined(builtin_pursuit_scenario_names()) + "), got '" +
                      core::printable(base) + "'");
    }
    if (depth >= kMaxBaseDepth) top.fail("base", "the chain of bases is a cycle");
    d = pursuit_draft(base_text, builtin_source("scenarios/pursuit/", base), data_dir, depth + 1);
  }
  PursuitScenario& s = d.s;
  if (!top.read("name", s.name)) s.name = default_name(source, s.name);
  read_arm(top, top.has("base"), s.arm, s.arm_file_model);
  read_joints(top, s.joints);
  top.read("seed", s.seed);
  top.read("duration_s", s.duration_s, 1.0, 1e6);
  top.read("warmup_s", s.warmup_s, 0.0, 1e6);
  top.read("controller_period_s", s.controller_period_s, 1e-4, 1.0);
  top.read("pursuit_distance_m", s.distance_m, 0.0, 20.0);
  if (top.has("motion")) d.motion = parse_motion(top, data_dir);
  if (const auto p = top.optional_map("planning", {"horizon", "steps", "lambda",
                                                   "terminal_weight", "max_iterations"})) {
    read_planner_settings(*p, s.planner, s.controller_period_s);
  }
  return d;
}

template <class Draft>
void finish_motion(Draft& d, const std::string& source, std::uint64_t seed) {
  if (!d.motion) {
    throw std::invalid_argument(source + ": motion: missing (a file without base must give "
                                         "its motion)");
  }
  const BuiltMotion built = build_motion(*d.motion, d.s.arm_model(), seed);
  d.s.motion = built.motion;
  d.s.scene = built.scene;
}

std::string read_scenario_file(const std::string& path, const std::vector<std::string>& names) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw std::invalid_argument("scenario '" + core::printable(path, 200) +
                                "' is neither a file nor a built-in name (" + joined(names) + ")");
  }
  return core::read_text_file(path);
}

template <class Files>
std::string_view find_builtin(const Files& files, std::string_view name) noexcept {
  for (const auto& f : files) {
    if (f.name == name) return f.yaml;
  }
  return {};
}

// The installation of a parsed, validated scenario.
template <class Draft>
Installation installation_of(Draft& d, const std::string& source,
                             std::optional<std::uint64_t> seed_override) {
  d.s.seed = seed_override.value_or(d.s.seed);
  finish_motion(d, source, d.s.seed);
  validated(source, [&] { d.s.validate(); });
  Installation in{d.s.name, d.s.arm_model(), d.s.scene, d.motion->flng_file, d.motion->lngc_file,
                  Eigen::Vector3d::Zero()};
  if (in.scene) {
    const sea::SceneLayout& l = in.scene->layout;
    in.manifold_rest_0 =
        l.lngc_origin_r +
        Eigen::AngleAxisd(l.lngc_heading_rad, Eigen::Vector3d::UnitZ()) * l.manifold_lngc -
        l.arm_foot_flng;
  } else {
    in.manifold_rest_0 = in.arm.flanging_area.center_m();
  }
  return in;
}

}  // namespace

kin::ArmModel ConnectionScenario::arm_model() const {
  return arm_file_model ? *arm_file_model : kin::load_builtin_loading_arm(arm);
}

kin::ArmModel PursuitScenario::arm_model() const {
  return arm_file_model ? *arm_file_model : kin::load_builtin_loading_arm(arm);
}

Installation load_installation(const std::string& file_or_name, ScenarioKind kind,
                               const std::filesystem::path& data_dir) {
  if (kind == ScenarioKind::Pursuit) {
    std::string_view text = builtin_pursuit_scenario_yaml(file_or_name);
    std::string source = builtin_source("scenarios/pursuit/", file_or_name), file;
    if (text.empty()) {
      file = read_scenario_file(file_or_name, builtin_pursuit_scenario_names());
      text = file;
      source = file_or_name;
    }
    PursuitDraft d = pursuit_draft(text, source, data_dir, 0);
    return installation_of(d, source, std::nullopt);
  }
  std::string_view text = builtin_connection_scenario_yaml(file_or_name);
  std::string source =
      builtin_source("scenarios/", file_or_name == "default" ? "dcma-sine" : file_or_name);
  std::string file;
  if (text.empty()) {
    file = read_scenario_file(file_or_name, builtin_connection_scenario_names());
    text = file;
    source = file_or_name;
  }
  ConnectionDraft d = connection_draft(text, source, data_dir, 0);
  return installation_of(d, source, std::nullopt);
}

std::string_view builtin_connection_scenario_yaml(std::string_view name) noexcept {
  return find_builtin(detail::builtin_connection_files(), name == "default" ? "dcma-sine" : name);
}

std::string_view builtin_pursuit_scenario_yaml(std::string_view name) noexcept {
  return find_builtin(detail::builtin_pursuit_files(), name);
}

ConnectionScenario parse_connection_scenario(std::string_view text, const std::string& source,
                                             std::optional<std::uint64_t> seed_override,
                                             const std::filesystem::path& data_dir) {
  ConnectionDraft d = connection_draft(text, source, data_dir, 0);
  d.s.seed = seed_override.value_or(d.s.seed);  // else the file's, else the base's
  finish_motion(d, source, d.s.seed);
  validated(source, [&] { d.s.validate(); });
  return std::move(d.s);
}

ConnectionScenario load_connection_scenario(const std::string& file_or_name,
                                            std::optional<std::uint64_t> seed_override,
                                            const std::filesystem::path& data_dir) {
  const std::string_view builtin = builtin_connection_scenario_yaml(file_or_name);
  if (!builtin.empty()) {
    return parse_connection_scenario(
        builtin,
        builtin_source("scenarios/", file_or_name == "default" ? "dcma-sine" : file_or_name),
        seed_override, data_dir);
  }
  return parse_connection_scenario(
      read_scenario_file(file_or_name, builtin_connection_scenario_names()), file_or_name,
      seed_override, data_dir);
}

PursuitScenario parse_pursuit_scenario(std::string_view text, const std::string& source,
                                       std::optional<std::uint64_t> seed_override,
                                       const std::filesystem::path& data_dir) {
  PursuitDraft d = pursuit_draft(text, source, data_dir, 0);
  d.s.seed = seed_override.value_or(d.s.seed);  // else the file's, else the base's
  finish_motion(d, source, d.s.seed);
  validated(source, [&] { d.s.validate(); });
  return std::move(d.s);
}

PursuitScenario load_pursuit_scenario(const std::string& file_or_name,
                                      std::optional<std::uint64_t> seed_override,
                                      const std::filesystem::path& data_dir) {
  const std::string_view builtin = builtin_pursuit_scenario_yaml(file_or_name);
  if (!builtin.empty()) {
    return parse_pursuit_scenario(builtin, builtin_source("scenarios/pursuit/", file_or_name),
                                  seed_override, data_dir);
  }
  return parse_pursuit_scenario(
      read_scenario_file(file_or_name, builtin_pursuit_scenario_names()), file_or_name,
      seed_override, data_dir);
}

}  // namespace mla::sim
