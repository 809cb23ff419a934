// Scenario files: the built-in scenarios are the shipped files (same text, same scenario, same
// metrics); a seed given to the loader wins over the file's and builds the sea; every key is
// checked strictly, with the file, the line, the key path, the expected value and the value.
#include "mla/sim/scenario_file.hpp"

#include <gtest/gtest.h>

#include "../expect_invalid.hpp"

#include <limits>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "mla/sim/connection_report.hpp"
#include "mla/sim/pursuit_report.hpp"

#ifndef MLA_SOURCE_DIR
#define MLA_SOURCE_DIR "."
#endif

namespace mla::sim {
namespace {

const std::string kScenarios = std::string(MLA_SOURCE_DIR) + "/scenarios/";

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The manifold's path at a few instants: equal paths mean the same motion (and sea seed).
std::vector<double> motion_samples(const ManifoldMotion& m) {
  std::vector<double> out;
  for (double t : {0.0, 3.7, 41.0, 133.3}) {
    const ManifoldSample s = m.at(t);
    for (int i = 0; i < 3; ++i) out.push_back(s.X_0m.translation()[i]);
    out.push_back(s.attitude.roll_rad);
  }
  return out;
}

void expect_same(const ConnectionScenario& a, const ConnectionScenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.arm, b.arm);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(a.controller_period_s, b.controller_period_s);
  EXPECT_EQ(a.planner_kind, b.planner_kind);
  EXPECT_EQ(a.reference, b.reference);
  EXPECT_EQ(a.predictor_model, b.predictor_model);
  EXPECT_EQ(a.predictor_kind, b.predictor_kind);
  EXPECT_EQ(a.planning_steps(), b.planning_steps());
  EXPECT_EQ(a.planner.horizon, b.planner.horizon);
  EXPECT_EQ(a.planner.lambda, b.planner.lambda);
  EXPECT_EQ(a.planner.terminal_weight, b.planner.terminal_weight);
  EXPECT_EQ(a.planner.max_iterations, b.planner.max_iterations);
  const auto& p = a.procedure;
  const auto& q = b.procedure;
  EXPECT_EQ(p.pursuit_distance_m, q.pursuit_distance_m);
  EXPECT_EQ(p.final_distance_m, q.final_distance_m);
  EXPECT_EQ(p.distance_limits.v_max, q.distance_limits.v_max);
  EXPECT_EQ(p.distance_limits.a_max, q.distance_limits.a_max);
  EXPECT_EQ(p.distance_limits.j_max, q.distance_limits.j_max);
  EXPECT_EQ(p.clamp_tolerance_m, q.clamp_tolerance_m);
  EXPECT_EQ(p.joint_margin_stop_rad, q.joint_margin_stop_rad);
  EXPECT_EQ(a.total_station.outlier_m, b.total_station.outlier_m);
  EXPECT_EQ(a.imu.noise_rad, b.imu.noise_rad);
  EXPECT_EQ(a.operator_script.approach_after_s, b.operator_script.approach_after_s);
  EXPECT_EQ(a.operator_script.clamped_hold_s, b.operator_script.clamped_hold_s);
  EXPECT_EQ(a.faults.size(), b.faults.size());
  EXPECT_EQ(bool(a.scene), bool(b.scene));
  EXPECT_EQ(motion_samples(*a.motion), motion_samples(*b.motion));
}

// Metrics that must match exactly between two runs of one scenario (not the wall time).
std::string connection_fingerprint(const ConnectionResult& r) {
  std::ostringstream out;
  out.precision(17);
  const ConnectionMetrics& m = r.metrics;
  out << m.connected << ' ' << m.pursuit_error_max_m.value_or(-1.0) << ' '
      << m.coupler_error_at_clamp_m.value_or(-1.0) << ' ' << m.stops << ' ' << m.limit_violations << ' ' << m.ik_failures << ' ' << m.simulated_s
      << ' ' << m.final_phase << ' ' << r.series.coupler_error_m.size();
  for (const auto& ph : m.phases) out << ' ' << ph.error_max_m << ' ' << ph.alarms;
  return out.str();
}

TEST(ScenarioFile, TheBuiltInsAreTheShippedFiles) {
  int count = 0;
  for (const std::string& name : builtin_connection_scenario_names()) {
    if (name == "default") continue;
    EXPECT_EQ(std::string(builtin_connection_scenario_yaml(name)),
              read_text(kScenarios + name + ".yaml"))
        << name << ": the embedded text is not the file (re-run cmake)";
    ++count;
  }
  EXPECT_GE(count, 7);
  // Every shipped file is a built-in (nothing in scenarios/ escapes the embedding).
  for (const auto& entry : std::filesystem::directory_iterator(kScenarios)) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_FALSE(builtin_connection_scenario_yaml(entry.path().stem().string()).empty())
        << entry.path();
  }
  for (const std::string& name : builtin_pursuit_scenario_names()) {
    EXPECT_EQ(std::string(builtin_pursuit_scenario_yaml(name)),
              read_text(kScenarios + "pursuit/" + name + ".yaml"))
        << name;
  }
  EXPECT_EQ(builtin_pursuit_scenario_names().size(), 4u);
  EXPECT_EQ(builtin_connection_scenario_yaml("default"), builtin_connection_scenario_yaml("dcma-sine"));
  EXPECT_TRUE(builtin_connection_scenario_yaml("nope").empty());
  EXPECT_THROW((void)builtin_connection_scenario("nope"), std::invalid_argument);
  EXPECT_THROW((void)builtin_pursuit_scenario("nope"), std::invalid_argument);
}

// Loading the file and the built-in name give the same scenario and the same metrics.
TEST(ScenarioFile, FileAndBuiltInNameGiveIdenticalScenariosAndMetrics) {
  for (const std::string name : {"dcma-sine", "olaf-sine", "olaf-reference-sea",
                                 "dcma-reference-sea", "faults-dcma-sine"}) {
    SCOPED_TRACE(name);
    ConnectionScenario file = load_connection_scenario(kScenarios + name + ".yaml");
    ConnectionScenario builtin = builtin_connection_scenario(name);
    expect_same(file, builtin);
    file.duration_s = builtin.duration_s = 70.0;  // through deploying into the pursuit
    EXPECT_EQ(connection_fingerprint(run_connection(file)),
              connection_fingerprint(run_connection(builtin)));
  }
  expect_same(builtin_connection_scenario("default"), builtin_connection_scenario("dcma-sine"));
  for (const std::string& name : builtin_pursuit_scenario_names()) {
    SCOPED_TRACE(name);
    PursuitScenario file = load_pursuit_scenario(kScenarios + "pursuit/" + name + ".yaml");
    PursuitScenario builtin = builtin_pursuit_scenario(name);
    EXPECT_EQ(file.planner.horizon, builtin.planner.horizon);
    EXPECT_EQ(file.planning_steps(), builtin.planning_steps());
    EXPECT_EQ(file.planner.terminal_weight, builtin.planner.terminal_weight);
    EXPECT_EQ(file.distance_m, builtin.distance_m);
    EXPECT_EQ(file.warmup_s, builtin.warmup_s);
    EXPECT_EQ(motion_samples(*file.motion), motion_samples(*builtin.motion));
    file.duration_s = builtin.duration_s = 45.0;
    const auto a = run_pursuit(file, PlannerKind::Predictive, ReferenceKind::Oracle);
    const auto b = run_pursuit(builtin, PlannerKind::Predictive, ReferenceKind::Oracle);
    EXPECT_EQ(a.metrics.x_err_max_m, b.metrics.x_err_max_m);
    EXPECT_EQ(a.metrics.x_err_rms_m, b.metrics.x_err_rms_m);
  }
}

// The values the thesis' experiments and the shipped files state.
TEST(ScenarioFile, TheBuiltInsHaveTheDocumentedSettings) {
  const ConnectionScenario olaf = builtin_connection_scenario("olaf-sine");
  EXPECT_EQ(olaf.planner.horizon, 8);  // not the thesis' 4: docs/sim.md
  EXPECT_EQ(olaf.planning_steps(), 14);
  EXPECT_EQ(olaf.procedure.clamp_tolerance_m, 0.025);
  const ConnectionScenario dcma = builtin_connection_scenario("dcma-sine");
  EXPECT_EQ(dcma.planner.horizon, 6);
  EXPECT_EQ(dcma.planner.terminal_weight, 0.001);
  EXPECT_NEAR(dcma.procedure.joint_margin_warning_rad, 0.05, 1e-5);
  EXPECT_NEAR(dcma.imu.noise_rad, 2e-4, 1e-8);
  const ConnectionScenario sea = builtin_connection_scenario("olaf-reference-sea");
  ASSERT_TRUE(sea.scene);
  EXPECT_NEAR(sea.scene->sea.hs_m, 0.5, 1e-12);  // Hs 2 m Froude-scaled to 1/4
  EXPECT_EQ(sea.planner.horizon, 8);
  EXPECT_EQ(builtin_pursuit_scenario("dcma-sine").planner.horizon, 10);
  EXPECT_EQ(builtin_pursuit_scenario("olaf-reference-sea").duration_s, 600.0);
  const ConnectionScenario faults = builtin_connection_scenario("faults-dcma-sine");
  ASSERT_EQ(faults.faults.size(), 1u);
  EXPECT_EQ(faults.faults[0].kind, FaultKind::TotalStationDropout);
  EXPECT_EQ(faults.faults[0].duration_s, 2.0);
}

// --seed wins over the file's seed, and the sea is built with it.
TEST(ScenarioFile, ASeedOverrideWinsAndBuildsTheSea) {
  const std::string file = kScenarios + "olaf-reference-sea.yaml";  // seed: 1
  ConnectionScenario s5 = load_connection_scenario(file, 5);
  ConnectionScenario s6 = load_connection_scenario(file, 6);
  ConnectionScenario s1 = load_connection_scenario(file, 1);
  const ConnectionScenario plain = load_connection_scenario(file);
  EXPECT_EQ(s5.seed, 5u);
  EXPECT_EQ(s6.seed, 6u);
  EXPECT_EQ(plain.seed, 1u);
  EXPECT_NE(motion_samples(*s5.motion), motion_samples(*s6.motion));  // another sea
  EXPECT_EQ(motion_samples(*s1.motion), motion_samples(*plain.motion));
  // The built-in with the same seed is the same sea.
  EXPECT_EQ(motion_samples(*s5.motion),
            motion_samples(*builtin_connection_scenario("olaf-reference-sea", 5).motion));
  s5.duration_s = s6.duration_s = s1.duration_s = 12.0;
  ConnectionScenario p = plain;
  p.duration_s = 12.0;
  const ConnectionResult r5 = run_connection(s5), r6 = run_connection(s6);
  EXPECT_NE(r5.series.manifold_p0, r6.series.manifold_p0);
  EXPECT_NE(connection_metrics_json(r5).find("\"seed\": 5"), std::string::npos);
  EXPECT_NE(connection_metrics_json(r6).find("\"seed\": 6"), std::string::npos);
  EXPECT_EQ(connection_fingerprint(run_connection(s1)), connection_fingerprint(run_connection(p)));
  // A file without a name is named after itself, not after its base.
  EXPECT_EQ(parse_connection_scenario("base: dcma-sine\n", "dir/my-variant.yaml").name, "my-variant");
  EXPECT_EQ(parse_pursuit_scenario("base: dcma-sine\n", "v.yaml").name, "v");
  // A seed in a file over a base, then an override over both.
  const std::string text = "base: olaf-reference-sea\nseed: 9\n";
  EXPECT_EQ(parse_connection_scenario(text, "t.yaml").seed, 9u);
  const ConnectionScenario t4 = parse_connection_scenario(text, "t.yaml", 4);
  EXPECT_EQ(t4.seed, 4u);
  EXPECT_EQ(motion_samples(*t4.motion), motion_samples(*load_connection_scenario(file, 4).motion));
  // The pursuit loader likewise.
  const PursuitScenario q3 = load_pursuit_scenario("olaf-reference-sea", 3);
  const PursuitScenario q4 = load_pursuit_scenario("olaf-reference-sea", 4);
  EXPECT_EQ(q3.seed, 3u);
  EXPECT_NE(motion_samples(*q3.motion), motion_samples(*q4.motion));
  EXPECT_EQ(load_pursuit_scenario("olaf-reference-sea").seed, 1u);
  EXPECT_EQ(parse_pursuit_scenario("base: olaf-reference-sea\nseed: 7\n", "p.yaml", 3).seed, 3u);
  EXPECT_EQ(parse_pursuit_scenario("base: olaf-reference-sea\nseed: 7\n", "p.yaml").seed, 7u);
}

// Every key a file can give, read with its unit.
TEST(ScenarioFile, EveryKeyIsRead) {
  const ConnectionScenario s = parse_connection_scenario(
      "base: dcma-sine\n"
      "name: all\n"
      "description: every key\n"
      "arm: dcma\n"
      "seed: 12\n"
      "duration_s: 100\n"
      "controller_period_s: 0.02\n"
      "motion: {type: sea, hs_m: 1.5, period_s: 8, period_kind: tp, gamma: 3.3, direction_deg: 45, "
      "scale: 2, vessels: parametric}\n"
      "planning: {planner: reactive, reference: predicted, predictor: ann1, horizon: 5, steps: 20, "
      "lambda: 0.01, terminal_weight: 0.5, max_iterations: 4}\n"
      "procedure: {pursuit_distance_m: 1.5, final_distance_m: 0.05, distance_velocity_m_s: 0.04,\n"
      "  distance_acceleration_m_s2: 0.02, distance_jerk_m_s3: 0.03, reached_tolerance_m: 0.04,\n"
      "  reached_hold_s: 3, clamp_tolerance_m: 0.09, unclamp_time_s: 4, error_warning_m: 0.04,\n"
      "  error_stop_m: 0.09, speed_warning_m_s: 0.4, speed_stop_m_s: 0.9,\n"
      "  joint_margin_warning_deg: 3, joint_margin_stop_deg: 1.5, joint_margin_release_deg: 0.5}\n"
      "sensors:\n"
      "  total_station: {rate_hz: 20, latency_s: 0.2, noise_m: 0.002, noise_ppm: 2, timeout_s: 0.6, "
      "outlier_m: 0.4}\n"
      "  imu: {rate_hz: 50, latency_s: 0.02, noise_deg: 0.1, timeout_s: 0.7, outlier_deg: 10}\n"
      "operator: {deploy_at_s: 3, approach_after_s: 15, flange_at_heave_zero: false, "
      "clamped_hold_s: -1, resume_after_stop: true, resume_delay_s: 7}\n"
      "faults:\n"
      "  - {type: total_station_dropout, at_s: 60, duration_s: 2}\n"
      "  - {type: total_station_outlier, at_s: 70, duration_s: 0.5, magnitude_m: 0.2}\n"
      "  - {type: imu_frozen, at_s: 80, duration_s: 3}\n"
      "  - {type: emergency_stop, phase: approach, after_s: 4}\n"
      "  - {type: emergency_stop, at_s: 90}\n",
      "all.yaml");
  constexpr double deg = 3.14159265358979323846 / 180.0;
  EXPECT_EQ(s.name, "all");
  EXPECT_EQ(s.description, "every key");
  EXPECT_EQ(s.seed, 12u);
  EXPECT_EQ(s.duration_s, 100.0);
  EXPECT_EQ(s.controller_period_s, 0.02);
  ASSERT_TRUE(s.scene);
  EXPECT_NEAR(s.scene->sea.hs_m, 0.75, 1e-12);
  EXPECT_EQ(s.scene->sea.period_kind, sea::PeriodKind::Peak);
  EXPECT_EQ(s.scene->sea.gamma.value_or(0.0), 3.3);
  EXPECT_NEAR(s.scene->sea.direction_rad, 45 * deg, 1e-15);
  EXPECT_EQ(s.planner_kind, PlannerKind::Reactive);
  EXPECT_EQ(s.reference, HorizonReference::Predicted);
  EXPECT_EQ(s.predictor_kind, "ann1");
  EXPECT_EQ(s.planner.horizon, 5);
  EXPECT_EQ(s.planning_steps(), 20);
  EXPECT_EQ(s.planner.lambda, 0.01);
  EXPECT_EQ(s.planner.terminal_weight, 0.5);
  EXPECT_EQ(s.planner.max_iterations, 4);
  const auto& o = s.procedure;
  EXPECT_EQ(o.pursuit_distance_m, 1.5);
  EXPECT_EQ(o.final_distance_m, 0.05);
  EXPECT_EQ(o.distance_limits.v_max, 0.04);
  EXPECT_EQ(o.distance_limits.a_max, 0.02);
  EXPECT_EQ(o.distance_limits.d_max, 0.02);
  EXPECT_EQ(o.distance_limits.j_max, 0.03);
  EXPECT_EQ(o.reached_tolerance_m, 0.04);
  EXPECT_EQ(o.reached_hold_s, 3.0);
  EXPECT_EQ(o.clamp_tolerance_m, 0.09);
  EXPECT_EQ(o.unclamp_time_s, 4.0);
  EXPECT_EQ(o.error_warning_m, 0.04);
  EXPECT_EQ(o.error_stop_m, 0.09);
  EXPECT_EQ(o.speed_warning_m_s, 0.4);
  EXPECT_EQ(o.speed_stop_m_s, 0.9);
  EXPECT_NEAR(o.joint_margin_warning_rad, 3 * deg, 1e-15);
  EXPECT_NEAR(o.joint_margin_stop_rad, 1.5 * deg, 1e-15);
  EXPECT_NEAR(o.joint_margin_release_rad, 0.5 * deg, 1e-15);
  EXPECT_EQ(s.total_station.rate_hz, 20.0);
  EXPECT_EQ(s.total_station.latency_s, 0.2);
  EXPECT_EQ(s.total_station.noise_m, 0.002);
  EXPECT_EQ(s.total_station.noise_ppm, 2.0);
  EXPECT_EQ(s.total_station.timeout_s, 0.6);
  EXPECT_EQ(s.total_station.outlier_m, 0.4);
  EXPECT_EQ(s.imu.rate_hz, 50.0);
  EXPECT_EQ(s.imu.latency_s, 0.02);
  EXPECT_NEAR(s.imu.noise_rad, 0.1 * deg, 1e-15);
  EXPECT_EQ(s.imu.timeout_s, 0.7);
  EXPECT_NEAR(s.imu.outlier_m, 10 * deg, 1e-15);
  EXPECT_EQ(s.operator_script.deploy_at_s, 3.0);
  EXPECT_EQ(s.operator_script.approach_after_s, 15.0);
  EXPECT_FALSE(s.operator_script.flange_at_heave_zero);
  EXPECT_EQ(s.operator_script.clamped_hold_s, -1.0);
  EXPECT_TRUE(s.operator_script.resume_after_stop);
  EXPECT_EQ(s.operator_script.resume_delay_s, 7.0);
  ASSERT_EQ(s.faults.size(), 5u);
  EXPECT_EQ(s.faults[1].kind, FaultKind::TotalStationOutlier);
  EXPECT_EQ(s.faults[1].magnitude_m, 0.2);
  EXPECT_EQ(s.faults[1].duration_s, 0.5);
  EXPECT_EQ(s.faults[2].kind, FaultKind::ImuFrozen);
  EXPECT_EQ(s.faults[3].kind, FaultKind::EmergencyStop);
  EXPECT_EQ(s.faults[3].phase, "approach");
  EXPECT_EQ(s.faults[3].after_s, 4.0);  // the delay after entering the phase
  EXPECT_LT(s.faults[3].at_s, 0.0);
  EXPECT_EQ(s.faults[4].at_s, 90.0);
  EXPECT_TRUE(s.faults[4].phase.empty());
}

void expect_connection_error(const std::string& yaml, const std::string& needle) {
  SCOPED_TRACE(yaml);
  mla::test::expect_invalid_argument([&] { (void)parse_connection_scenario(yaml, "test.yaml"); },
                                     needle);
}

TEST(ScenarioFile, TheClearanceMonitorsSwitchesAreRead) {
  const ConnectionScenario d = parse_connection_scenario("base: dcma-sine\n", "d.yaml");
  EXPECT_TRUE(d.procedure.clearance_stops);   // the defaults: act on the stop level, and retreat
  EXPECT_TRUE(d.procedure.clearance_retreats);
  const ConnectionScenario s = parse_connection_scenario(
      "base: dcma-sine\nprocedure: {clearance_stops: false, clearance_retreats: false}\n", "s.yaml");
  EXPECT_FALSE(s.procedure.clearance_stops);
  EXPECT_FALSE(s.procedure.clearance_retreats);
  EXPECT_TRUE(parse_connection_scenario("base: olaf-reference-sea\n", "o.yaml").procedure.clearance_stops);
  // The OLAF's files warn only (its target passes within the stop level over the LNGC's rail).
  EXPECT_FALSE(parse_connection_scenario("base: olaf-followable-sea\n", "f.yaml").procedure.clearance_stops);
  // The conservative monitor: the files of seas faster than the joints, by name.
  EXPECT_FALSE(d.procedure.clearance_conservative);
  EXPECT_TRUE(parse_connection_scenario("base: olaf-reference-sea\n", "o.yaml").procedure.clearance_conservative);
  EXPECT_TRUE(parse_connection_scenario("base: dcma-short-crested\n", "c.yaml").procedure.clearance_conservative);
  EXPECT_FALSE(parse_connection_scenario(
                   "base: dcma-reference-sea\nprocedure: {clearance_monitor: followed}\n", "r.yaml")
                   .procedure.clearance_conservative);
}

TEST(ScenarioFile, BadConnectionFilesAreRefusedAtTheirLine) {
  // Unknown and duplicate keys, at the line of the key.
  expect_connection_error("base: dcma-sine\nseed: 2\nhorizon: 4\n",
                          "test.yaml:3: horizon: is not a known key");
  expect_connection_error("base: dcma-sine\nplanning:\n  horizont: 4\n",
                          "test.yaml:3: planning.horizont: is not a known key");
  expect_connection_error("seed: 1\nbase: dcma-sine\nseed: 2\n",
                          "test.yaml:3: seed: appears twice (first on line 1)");
  expect_connection_error("base: dcma-sine\nplanning: {horizon: 4, horizon: 5}\n",
                          "test.yaml:2: planning.horizon: appears twice");
  // Keys that do not apply.
  expect_connection_error("base: dcma-sine\nmotion:\n  type: sine\n  hs_m: 2\n",
                          "test.yaml:4: motion.hs_m: does not apply to a sine motion");
  expect_connection_error("base: dcma-sine\nmotion: {type: sea, amplitude_y_m: 2}\n",
                          "motion.amplitude_y_m: does not apply to a sea motion");
  expect_connection_error("base: dcma-sine\nmotion: {type: sine, amplitude: 2}\n",
                          "motion.amplitude: is not a known key of a sine motion");
  expect_connection_error(
      "base: dcma-sine\nfaults:\n  - {type: total_station_dropout, at_s: 3, duration_s: 2}\n"
      "  - {type: total_station_dropout, at_s: 3, duration_s: 2, after_s: 1}\n",
      "test.yaml:4: faults[1].after_s: applies only with phase");
  expect_connection_error(
      "base: dcma-sine\nfaults: [{type: emergency_stop, at_s: 3, duration_s: 2}]\n",
      "faults[0].duration_s: does not apply to a fault of type emergency_stop");
  expect_connection_error(
      "base: dcma-sine\nfaults: [{type: imu_frozen, at_s: 3, duration_s: 1, magnitude_m: 1}]\n",
      "faults[0].magnitude_m: does not apply to a fault of type imu_frozen");
  expect_connection_error("base: dcma-sine\nfaults: [{type: emergency_stop, at_s: 3, after_s: 1}]\n",
                          "faults[0].after_s: applies only with phase");
  expect_connection_error("base: dcma-sine\nfaults: [{type: emergency_stop, at_s: 3, phase: pursuit}]\n",
                          "give either at_s or phase");
  expect_connection_error("base: dcma-sine\nfaults: [{type: emergency_stop}]\n",
                          "faults[0].at_s: give either at_s or phase");
  expect_connection_error("base: dcma-sine\nplanning: {predictor: ann1}\n",
                          "planning.predictor: applies only with reference: predicted");
  expect_connection_error("base: dcma-sine\nplanning: {reference: predicted, predictor: ann1, model: m.json}\n",
                          "planning.model: give predictor");
  expect_connection_error("base: dcma-sine\nplanning: {reference: predicted, model: no/such/model.json}\n",
                          "test.yaml:2: planning.model: expected a model file (mla predict train), "
                          "got 'no/such/model.json', which is not a file");
  expect_connection_error("base: dcma-sine\noperator: {resume_delay_s: 3}\n",
                          "operator.resume_delay_s: applies only with resume_after_stop: true");
  expect_connection_error("base: dcma-sine\narm: olaf\n",
                          "test.yaml:2: arm: is 'olaf' but the base scenario is for the dcma");
  // Names: phases, types, bases.
  expect_connection_error(
      "base: dcma-sine\nfaults:\n  - {type: emergency_stop, phase: persuit, after_s: 3}\n",
      "test.yaml:3: faults[0].phase: expected one of parked, deploying, pursuit, approach");
  expect_connection_error("base: dcma-sine\nfaults:\n  - {type: meteor, at_s: 3}\n",
                          "test.yaml:3: faults[0].type: expected one of total_station_dropout");
  expect_connection_error("base: dcma-sine\nfaults: [{at_s: 3}]\n",
                          "faults[0].type: missing (expected one of total_station_dropout");
  expect_connection_error("base: dcma-sine\nmotion: {type: waves}\n",
                          "motion.type: expected one of sine, sea, got 'waves'");
  expect_connection_error("base: nowhere\n",
                          "test.yaml:1: base: expected a built-in scenario (default, dcma-reference-sea");
  expect_connection_error("base: dcma-sine\nplanning: {planner: clever}\n",
                          "planning.planner: expected one of reactive, feedforward, predictive");
  // Types and ranges: the expected type and the value.
  expect_connection_error("base: dcma-sine\nplanning: {horizon: many}\n",
                          "planning.horizon: expected an integer, got 'many'");
  expect_connection_error("base: dcma-sine\nplanning: {horizon: 99}\n",
                          "planning.horizon: = 99 is out of range [1, 32]");
  expect_connection_error("base: dcma-sine\nduration_s: 0x10\n",
                          "duration_s: expected a finite decimal number, got '0x10'");
  expect_connection_error("base: dcma-sine\nmotion: {type: sine, amplitude_y_m: -1}\n",
                          "motion.amplitude_y_m: = -1 is out of range");
  expect_connection_error("base: dcma-sine\nmotion: {type: sea, hs_m: .nan}\n",
                          "motion.hs_m: expected a finite decimal number, got '.nan'");
  expect_connection_error("base: dcma-sine\nseed: -5\n", "seed: expected an integer in [0, 2^64 - 1], got '-5'");
  expect_connection_error("base: dcma-sine\noperator: {flange_at_heave_zero: maybe}\n",
                          "operator.flange_at_heave_zero: expected true or false, got 'maybe'");
  expect_connection_error("base: dcma-sine\nprocedure: 3\n", "procedure: expected a mapping, got '3'");
  expect_connection_error("base: dcma-sine\nprocedure: {clearance_stops: maybe}\n",
                          "procedure.clearance_stops: expected true or false, got 'maybe'");
  expect_connection_error("base: dcma-sine\nprocedure: {clearance_monitor: cautious}\n",
                          "procedure.clearance_monitor: expected one of followed, conservative, got 'cautious'");
  expect_connection_error("base: dcma-sine\nprocedure: {clearance_retreats: 1}\n",
                          "procedure.clearance_retreats: expected true or false, got '1'");
  expect_connection_error("base: dcma-sine\nprocedure:\n  clearance_retreats: false\n  clearance_retreats: true\n",
                          "procedure.clearance_retreats: appears twice");
  expect_connection_error("base: dcma-sine\nprocedure: {clearance_stop_m: .nan}\n",
                          "procedure.clearance_stop_m: expected a finite decimal number, got '.nan'");
  expect_connection_error("base: dcma-sine\nfaults: {type: imu_frozen}\n", "faults: expected a list");
  expect_connection_error(
      "base: dcma-sine\nfaults: [{type: total_station_dropout, at_s: 3, duration_s: 0}]\n",
      "faults[0].duration_s: = 0 is out of range");
  expect_connection_error("base: dcma-sine\nfaults: [{type: total_station_dropout, duration_s: 3}]\n",
                          "faults[0].at_s: give either at_s or phase");
  // A sensor fault without duration_s lasts to the end of the run.
  EXPECT_EQ(parse_connection_scenario("base: dcma-sine\nfaults: [{type: imu_frozen, at_s: 3}]\n",
                                      "t.yaml")
                .faults.at(0)
                .duration_s,
            std::numeric_limits<double>::infinity());
  // A sensor fault triggered by a phase, and the phase timeouts.
  const ConnectionScenario phased = parse_connection_scenario(
      "base: dcma-sine\nfaults: [{type: imu_frozen, phase: approach, after_s: 2, duration_s: 1}]\n"
      "procedure: {timeout_deploying_s: 50}\n",
      "t.yaml");
  ASSERT_EQ(phased.faults.size(), 1u);
  EXPECT_EQ(phased.faults[0].phase, "approach");
  EXPECT_EQ(phased.faults[0].after_s, 2.0);
  EXPECT_EQ(phased.faults[0].duration_s, 1.0);
  EXPECT_EQ(phased.procedure.timeouts.deploying_s, 50.0);
  expect_connection_error("base: dcma-sine\nprocedure: {timeout_deploying_s: 0}\n",
                          "procedure.timeout_deploying_s: = 0 is out of range");
  // T_p is a whole number of controller periods.
  expect_connection_error("base: dcma-sine\ncontroller_period_s: 0.025\n",
                          "whole number of controller periods");
  expect_connection_error("base: dcma-sine\nsensors: {total_station: {rate_hz: 0}}\n",
                          "sensors.total_station.rate_hz: = 0 is out of range");
  expect_connection_error("base: dcma-sine\nprocedure: {final_distance_m: 3.0}\n", "final_distance_m");
  expect_connection_error("arm: [1, 2\n", "test.yaml:2:1:");  // where the parser saw it
  expect_connection_error("arm: [1, 2\n", "YAML syntax");
  // A file without base gives its motion.
  expect_connection_error("arm: olaf\n", "test.yaml: motion: missing");
}

TEST(ScenarioFile, FilesThatCannotBeReadAreClearErrors) {
  try {
    (void)load_connection_scenario(kScenarios);  // a folder
    ADD_FAILURE() << "a folder was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
  }
  try {
    (void)load_connection_scenario("no/such/file.yaml");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("neither a file nor a built-in name (default, "),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)load_pursuit_scenario(kScenarios + "pursuit"), std::invalid_argument);
  EXPECT_THROW((void)load_pursuit_scenario("no/such/file.yaml"), std::invalid_argument);
}

void expect_pursuit_error(const std::string& text, const std::string& needle) {
  SCOPED_TRACE(text);
  mla::test::expect_invalid_argument([&] { (void)parse_pursuit_scenario(text, "bad.yaml"); },
                                     needle);
}

TEST(ScenarioFile, PursuitFilesOverrideTheirBaseStrictly) {
  const PursuitScenario file = parse_pursuit_scenario(
      "base: olaf-reference-sea\nseed: 9\nduration_s: 120\nwarmup_s: 10\n"
      "pursuit_distance_m: 0.3\ncontroller_period_s: 0.02\n"
      "motion: {type: sea, hs_m: 0.5, scale: 4}\nplanning: {horizon: 5, steps: 20, lambda: 0.1, "
      "terminal_weight: 0, max_iterations: 3}\n",
      "file.yaml");
  EXPECT_EQ(file.seed, 9u);
  EXPECT_EQ(file.duration_s, 120.0);
  EXPECT_EQ(file.warmup_s, 10.0);
  EXPECT_EQ(file.distance_m, 0.3);
  EXPECT_EQ(file.controller_period_s, 0.02);
  EXPECT_EQ(file.planner.horizon, 5);
  EXPECT_EQ(file.planning_steps(), 20);
  EXPECT_EQ(file.planner.lambda, 0.1);
  EXPECT_EQ(file.planner.terminal_weight, 0.0);
  EXPECT_EQ(file.planner.max_iterations, 3);
  ASSERT_TRUE(file.scene);
  EXPECT_NEAR(file.scene->sea.hs_m, 0.5 / 4.0, 1e-12);  // Froude-scaled to 1/4
  const PursuitScenario sine = parse_pursuit_scenario(
      "base: dcma-sine\nmotion: {type: sine, amplitude_y_m: 0.1, frequency_y_hz: 0.02}\n",
      "sine.yaml");
  EXPECT_FALSE(sine.scene);
  EXPECT_EQ(sine.arm, "dcma");
  EXPECT_EQ(sine.planner.horizon, 10);
  // The shipped followable sea serves both jobs: its base resolves in each kind's built-ins.
  const PursuitScenario followable = load_pursuit_scenario(kScenarios + "olaf-followable-sea.yaml");
  EXPECT_EQ(followable.name, "olaf-followable-sea");
  EXPECT_EQ(followable.duration_s, 600.0);  // the pursuit olaf-reference-sea's
  EXPECT_NEAR(followable.scene->sea.hs_m, 0.15 / 4.0, 1e-12);

  expect_pursuit_error("base: olaf-typo\n",
                       "bad.yaml:1: base: expected a built-in pursuit scenario (dcma-reference-sea");
  expect_pursuit_error("base: olaf-sine\nseed: 3\nhorizon: 4\n", "bad.yaml:3: horizon: is not a known key");
  expect_pursuit_error("base: olaf-sine\nprocedure: {final_distance_m: 0.1}\n",
                       "bad.yaml:2: procedure: is not a known key");
  expect_pursuit_error("base: olaf-sine\nplanning: {horizon: 99}\n",
                       "planning.horizon: = 99 is out of range");
  expect_pursuit_error("base: olaf-sine\nplanning: {steps: fast}\n",
                       "planning.steps: expected an integer, got 'fast'");
  expect_pursuit_error("base: olaf-sine\nplanning: {planner: reactive}\n",
                       "planning.planner: is not a known key");
  expect_pursuit_error("base: olaf-sine\nmotion:\n  type: sine\n  vessels: wamit\n",
                       "bad.yaml:4: motion.vessels: does not apply to a sine motion");
  expect_pursuit_error("base: olaf-sine\nwarmup_s: 500\nduration_s: 100\n", "warmup_s");
  expect_pursuit_error("base: olaf-sine\narm: kuka\n", "arm: expected one of dcma, olaf, got 'kuka'");
  expect_pursuit_error("base: olaf-sine\narm: dcma\n", "arm: is 'dcma' but the base scenario is for the olaf");
  expect_pursuit_error("base: olaf-sine\nname: a\nname: b\n", "bad.yaml:3: name: appears twice");
  expect_pursuit_error("duration_s: [1, 2\n", "YAML syntax");
  expect_pursuit_error("arm: olaf\nduration_s: 100\n", "motion: missing");
}

}  // namespace
}  // namespace mla::sim

namespace mla::sim {
namespace {

// `joints: hydraulic | ideal` in both file kinds, hydraulic by default; a valve fault names its
// joint and needs valves.
TEST(ScenarioFile, TheJointsAreHydraulicUnlessTheFileSaysIdeal) {
  EXPECT_EQ(parse_connection_scenario("base: dcma-sine\n", "t.yaml").joints, JointKind::Hydraulic);
  EXPECT_EQ(parse_connection_scenario("base: dcma-sine\njoints: ideal\n", "t.yaml").joints,
            JointKind::Ideal);
  EXPECT_EQ(parse_pursuit_scenario("base: olaf-sine\n", "t.yaml").joints, JointKind::Hydraulic);
  EXPECT_EQ(parse_pursuit_scenario("base: olaf-sine\njoints: ideal\n", "t.yaml").joints,
            JointKind::Ideal);
  expect_connection_error("base: dcma-sine\njoints: pneumatic\n",
                          "test.yaml:2: joints: expected one of hydraulic, ideal");
  expect_pursuit_error("base: olaf-sine\n\njoints: [hydraulic]\n", "bad.yaml:3: joints");
  const ConnectionScenario stuck = parse_connection_scenario(
      "base: dcma-sine\nfaults: [{type: valve_stuck, joint: beta, phase: pursuit, after_s: 2, "
      "duration_s: 1.5}]\n",
      "t.yaml");
  ASSERT_EQ(stuck.faults.size(), 1u);
  EXPECT_EQ(stuck.faults[0].kind, FaultKind::ValveStuck);
  EXPECT_EQ(stuck.faults[0].joint, 2);
  EXPECT_EQ(stuck.faults[0].duration_s, 1.5);
  expect_connection_error("base: dcma-sine\nfaults: [{type: valve_stuck, at_s: 3}]\n",
                          "faults[0].joint");
  expect_connection_error("base: dcma-sine\nfaults: [{type: valve_stuck, at_s: 3, joint: gamma}]\n",
                          "gamma");
  expect_connection_error("base: dcma-sine\nfaults: [{type: imu_frozen, at_s: 3, joint: phi}]\n",
                          "faults[0].joint: does not apply to a fault of type imu_frozen");
  ConnectionScenario ideal_stuck = stuck;
  ideal_stuck.joints = JointKind::Ideal;
  mla::test::expect_invalid_argument([&] { ideal_stuck.validate(); },
                                     "valve_stuck needs joints = hydraulic");
  // The hydraulic plant steps 1 ms: the controller period must be a whole number of them.
  ConnectionScenario odd = parse_connection_scenario("base: dcma-sine\n", "t.yaml");
  odd.controller_period_s = 0.0305;
  odd.planner.planning_period_s = 27 * 0.0305;
  mla::test::expect_invalid_argument([&] { odd.validate(); },
                                     "joints = hydraulic: the controller period 0.0305 s");
  odd.joints = JointKind::Ideal;
  EXPECT_NO_THROW(odd.validate());
}

}  // namespace
}  // namespace mla::sim
