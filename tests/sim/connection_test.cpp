// The closed-loop connection (thesis Sec. 5.3): the DCMA sine experiment connects for every
// seed; injected faults end in a controlled stop or a recovery, never a limit violation; the
// run is deterministic; scenario files are validated key by key.
#include "mla/sim/connection.hpp"

#include <gtest/gtest.h>

#include "../expect_invalid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "mla/sim/connection_report.hpp"
#include "mla/kin/arm_file.hpp"
#include "mla/sim/scenario_checks.hpp"
#include "mla/sim/scenario_file.hpp"

#ifndef MLA_SOURCE_DIR
#define MLA_SOURCE_DIR "."
#endif

namespace mla::sim {
namespace {

// The thesis' sine experiments (Sec. 5.3.2.1 OLAF, 5.3.2.2 DCMA) connect for every seed, with
// the hydraulic joints (the default) and with ideal ones. The bounds are the measured figures
// with a margin (docs/results.md).
struct SineBounds {
  const char* scenario;
  JointKind joints;
  double pursuit_error_max_m, tracking_err_max_deg;
};

TEST(Connection, SineExperimentsConnectForTenSeeds) {
  const SineBounds cases[] = {{"dcma-sine", JointKind::Hydraulic, 0.060, 0.3},
                              {"dcma-sine", JointKind::Ideal, 0.040, 0.0},
                              {"olaf-sine", JointKind::Hydraulic, 0.015, 0.8},
                              {"olaf-sine", JointKind::Ideal, 0.010, 0.0}};
  for (const SineBounds& c : cases) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      ConnectionScenario s = builtin_connection_scenario(c.scenario, seed);
      s.joints = c.joints;
      const ConnectionResult r = run_connection(s);
      const ConnectionMetrics& m = r.metrics;
      double tracking = 0.0;
      for (double e : m.joint_tracking_err_max_rad) tracking = std::max(tracking, e * 180.0 / M_PI);
      std::printf("%s, %s joints, seed %2llu: connected %d, at the clamp %.1f mm, pursuit max "
                  "%.1f mm, tracking %.3f deg, clearance %.3f m, %.0fx real time\n",
                  c.scenario, to_string(c.joints), static_cast<unsigned long long>(seed),
                  m.connected, 1e3 * m.coupler_error_at_clamp_m.value_or(-1.0),
                  1e3 * m.pursuit_error_max_m.value_or(-1.0), tracking, m.clearance.minimum_m,
                  m.simulated_s / m.wall_s);
      const std::string where = std::string(c.scenario) + " " + to_string(c.joints) + " seed " +
                                std::to_string(seed);
      EXPECT_EQ(m.joints, c.joints);
      EXPECT_TRUE(m.connected) << where;
      ASSERT_TRUE(m.pursuit_error_max_m && m.coupler_error_at_clamp_m) << where;
      EXPECT_LT(*m.pursuit_error_max_m, c.pursuit_error_max_m) << where;
      EXPECT_LT(*m.coupler_error_at_clamp_m, m.tolerance_m) << where;
      EXPECT_LE(tracking, c.tracking_err_max_deg) << where;
      if (c.joints == JointKind::Hydraulic) {
        EXPECT_GT(tracking, 0.0) << where;
      }
      EXPECT_EQ(m.generator_failures, 0);
      EXPECT_EQ(m.following_error_stops, 0);
      EXPECT_TRUE(m.undefined_reasons.empty());
      EXPECT_EQ(m.limit_violations, 0);
      EXPECT_EQ(m.stops, 0);
      EXPECT_EQ(m.final_phase, "parked") << where;  // disconnected and back in parking
      EXPECT_GT(m.clearance.minimum_m, 0.0) << where << ": " << m.clearance.obstacle;
      EXPECT_EQ(m.clearance.coupler_no_go_depth_max_m, 0.0) << where;
    }
  }
}

TEST(Connection, ConnectsWithThePredictedReference) {
  // Measurement (noise, latency) -> ridge prediction -> IK -> planning -> hydraulic joints, for
  // three seeds (the bound: the hydraulic sine experiment's, above).
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    ConnectionScenario s = builtin_connection_scenario("dcma-sine", seed);
    s.reference = HorizonReference::Predicted;
    s.predictor_kind = "linear";
    const ConnectionResult r = run_connection(s);
    std::printf("predicted reference, seed %llu: connected %d, pursuit max %.1f mm\n",
                static_cast<unsigned long long>(seed), r.metrics.connected,
                1e3 * r.metrics.pursuit_error_max_m.value_or(-1.0));
    EXPECT_TRUE(r.metrics.connected);
    EXPECT_LT(r.metrics.pursuit_error_max_m.value_or(1.0), 0.060);
    EXPECT_EQ(r.metrics.limit_violations, 0);
  }
}

// In a sea scene the predictor trains on a synthesized record of the scene, with the total
// station's noise (trained on exact poses, its weights turned the 1 mm noise of the samples
// into 0.45 m of error 3.2 s ahead, and the predicted reference never connected). The OLAF in
// a head sea it can follow: with the prediction its pursuit is closer than with the measured
// pose held (persistence), and it connects.
TEST(Connection, ThePredictedReferenceOfASeaSceneBeatsPersistence) {
  const auto run = [](const char* reference) {
    const std::string yaml = std::string(
        "name: predicted-sea\nbase: olaf-sine\nduration_s: 200\n"
        "motion: {type: sea, hs_m: 0.25, period_s: 8, period_kind: tp, direction_deg: 0, "
        "scale: 4, vessels: parametric}\nplanning: {reference: ") + reference + "}\n";
    return run_connection(parse_connection_scenario(yaml, "predicted-sea.yaml"));
  };
  const ConnectionResult predicted = run("predicted"), held = run("persistence");
  const double e_predicted = predicted.metrics.pursuit_error_max_m.value_or(1.0);
  const double e_held = held.metrics.pursuit_error_max_m.value_or(1.0);
  std::printf("sea scene, pursuit error max: predicted %.1f mm, persistence %.1f mm\n",
              1e3 * e_predicted, 1e3 * e_held);
  EXPECT_TRUE(predicted.metrics.connected);
  EXPECT_LT(e_predicted, 0.75 * e_held);
  EXPECT_GT(predicted.metrics.clearance.minimum_m, 0.0);
}

// How far the coupler went beyond the plane at d_p in front of the manifold (y_0, the target's
// plane) while lower than `height_m` above the manifold, in the deployment, the pursuit and the
// return [m] (<= 0: never).
double deepest_beyond_the_plane(const ConnectionResult& r, double height_m) {
  const ConnectionSeries& s = r.series;
  const double d_p = r.scenario.procedure.pursuit_distance_m;
  double deepest = -1e9;
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    const auto phase = static_cast<connect::Phase>(s.phase[i]);
    if (phase != connect::Phase::Deploying && phase != connect::Phase::Pursuit &&
        phase != connect::Phase::Returning) {
      continue;
    }
    const double dy = s.coupler_p0[i][1] - s.manifold_p0[i][1];
    const double dz = s.coupler_p0[i][2] - s.manifold_p0[i][2];
    if (dz < height_m) deepest = std::max(deepest, d_p - dy);
  }
  return deepest;
}

// The safe deployment path keeps the coupler in front of the manifold (within the tracking
// tolerance of the d_p plane) until the approach, where the direct deployment swings metres out
// over it; both connect.
TEST(Connection, TheDeploymentComesDownInFrontOfTheManifold) {
  for (const char* name : {"dcma-sine", "olaf-sine"}) {
    ConnectionScenario s = builtin_connection_scenario(name);
    const double d_p = s.procedure.pursuit_distance_m, height = 3.0 * d_p;
    const ConnectionResult safe = run_connection(s);
    s.deployment = ConnectionScenario::Deployment::Direct;
    s.procedure.clearance_stops = false;  // (with them, the monitor catches the direct swing)
    const ConnectionResult direct = run_connection(s);
    const double beyond_safe = deepest_beyond_the_plane(safe, height);
    const double beyond_direct = deepest_beyond_the_plane(direct, height);
    std::printf("%s: beyond the d_p plane within %.2f m above the manifold: safe path %.3f m, "
                "direct %.3f m (d_p %.2f m)\n",
                name, height, beyond_safe, beyond_direct, d_p);
    EXPECT_TRUE(safe.metrics.connected && direct.metrics.connected) << name;
    EXPECT_LT(beyond_safe, 0.25 * d_p) << name;
    EXPECT_GT(beyond_direct, 0.5 * d_p) << name;  // what the path prevents
  }
}

TEST(Connection, OlafSineConnects) {
  const ConnectionResult r = run_connection(builtin_connection_scenario("olaf-sine"));
  EXPECT_TRUE(r.metrics.connected);
  EXPECT_LT(r.metrics.coupler_error_at_clamp_m.value_or(1.0), r.metrics.tolerance_m);
  EXPECT_EQ(r.metrics.limit_violations, 0);
}

// "alarm stop <cause>..." with a known cause.
bool names_a_stop_cause(const std::string& event) {
  for (int c = 0; c < connect::kAlarmCauseCount; ++c) {
    const std::string head =
        std::string("alarm stop ") + connect::to_string(static_cast<connect::AlarmCause>(c));
    if (event.rfind(head, 0) == 0) return true;
  }
  return false;
}

std::size_t count_events(const ConnectionResult& r, const std::string& prefix) {
  std::size_t n = 0;
  for (const ConnectionEvent& e : r.events) n += e.what.rfind(prefix, 0) == 0 ? 1 : 0;
  return n;
}

ConnectionResult run_with_fault(const Fault& fault) {
  ConnectionScenario s = builtin_connection_scenario("dcma-sine");
  s.faults = {fault};
  s.duration_s = 300.0;
  return run_connection(s);
}

TEST(Connection, InjectedFaultsEndInAControlledStop) {
  struct Case {
    const char* name;
    Fault fault;
  };
  const Case cases[] = {
      {"total station dropout 2 s",
       {.kind = FaultKind::TotalStationDropout, .at_s = 60.0, .duration_s = 2.0}},
      {"total station outlier 1 m",
       {.kind = FaultKind::TotalStationOutlier, .at_s = 60.0, .duration_s = 0.15, .magnitude_m = 1.0}},
      {"frozen IMU", {.kind = FaultKind::ImuFrozen, .at_s = 60.0}},
      {"emergency stop during the approach",
       {.kind = FaultKind::EmergencyStop, .phase = "approach", .after_s = 3.0}},
      {"total station dropout 3 s into the pursuit",
       {.kind = FaultKind::TotalStationDropout, .phase = "pursuit", .after_s = 3.0, .duration_s = 2.0}},
      {"frozen IMU during the approach",
       {.kind = FaultKind::ImuFrozen, .phase = "approach", .after_s = 1.0, .duration_s = 5.0}},
      // The joint stops while its reference goes on: the following-error monitor stops the arm.
      {"alpha's valve stuck closed in the pursuit",
       {.kind = FaultKind::ValveStuck, .phase = "pursuit", .after_s = 3.0, .joint = 1}},
  };
  for (const Case& c : cases) {
    const ConnectionResult r = run_with_fault(c.fault);
    const ConnectionMetrics& m = r.metrics;
    std::printf("%s: stops %ld, final phase %s, violations %ld\n", c.name, m.stops,
                m.final_phase.c_str(), m.limit_violations);
    EXPECT_GE(m.stops, 1) << c.name;
    // Stopped for good, or retreated to park once the sensors were back and the manifold came
    // at the stopped arm (never after the e-stop or the drive failure).
    bool retreat = false;
    for (const ConnectionEvent& e : r.events) {
      retreat = retreat || e.what.find("retreat: the manifold approaches the stopped arm") != std::string::npos;
    }
    const bool locked = c.fault.kind == FaultKind::EmergencyStop || c.fault.kind == FaultKind::ValveStuck;
    EXPECT_FALSE(locked && retreat) << c.name;
    EXPECT_EQ(m.final_phase, retreat ? "parked" : "stopped") << c.name;
    // A locked arm is held where it stopped: the monitor warns as the manifold comes at it.
    if (locked) {
      EXPECT_GT(m.alarms[static_cast<int>(connect::AlarmCause::Clearance)].events, 0) << c.name;
    } else {
      EXPECT_GT(m.clearance.minimum_m, 0.0) << c.name;
    }
    std::printf("  smallest clearance %.3f m, retreat %d\n", m.clearance.minimum_m, retreat);
    EXPECT_FALSE(m.connected) << c.name;
    EXPECT_EQ(m.limit_violations, 0) << c.name;  // the stop itself is jerk-limited
    // The fault is in the events, and so is the alarm that stopped the arm, by its cause.
    bool injected = false, named_alarm = false;
    for (const ConnectionEvent& e : r.events) {
      injected = injected || e.what.rfind(std::string("fault injected: ") + to_string(c.fault.kind), 0) == 0;
      named_alarm = named_alarm || names_a_stop_cause(e.what);
    }
    EXPECT_TRUE(injected) << c.name;
    EXPECT_TRUE(named_alarm) << c.name;
    EXPECT_EQ(m.following_error_stops, c.fault.kind == FaultKind::ValveStuck ? 1 : 0) << c.name;
    // After the stop the joints stay at rest until the retreat, if any: no motion toward a
    // stale target.
    const ConnectionSeries& s = r.series;
    std::size_t stopped = 0;
    while (stopped < s.phase.size() && s.phase[stopped] != static_cast<int>(connect::Phase::Stopped)) ++stopped;
    ASSERT_LT(stopped, s.phase.size()) << c.name;
    for (std::size_t i = stopped + 1;
         i < s.phase.size() && s.phase[i] == static_cast<int>(connect::Phase::Stopped); ++i) {
      for (int j = 0; j < 4; ++j) EXPECT_EQ(s.q_ref[j][i], s.q_ref[j][stopped]) << c.name;
    }
  }
}

TEST(Connection, RecoversAfterADropoutWhenTheOperatorResumes) {
  ConnectionScenario s = builtin_connection_scenario("dcma-sine");
  s.faults = {{.kind = FaultKind::TotalStationDropout, .at_s = 60.0, .duration_s = 2.0}};
  s.operator_script.resume_after_stop = true;
  const ConnectionResult r = run_connection(s);
  EXPECT_EQ(r.metrics.stops, 1);
  EXPECT_TRUE(r.metrics.connected);
  EXPECT_EQ(r.metrics.limit_violations, 0);
}

TEST(Connection, EveryInjectedEmergencyStopFires) {
  // Two emergency stops, one by time and one by phase: each stops the arm, and the operator
  // resumes after each; the connection still completes.
  ConnectionScenario s = builtin_connection_scenario("dcma-sine");
  s.operator_script.resume_after_stop = true;
  s.faults = {{.kind = FaultKind::EmergencyStop, .at_s = 30.0},
              {.kind = FaultKind::EmergencyStop, .phase = "pursuit", .after_s = 5.0}};
  const ConnectionResult r = run_connection(s);
  EXPECT_EQ(count_events(r, "fault injected: emergency_stop"), 2u);
  EXPECT_EQ(r.metrics.stops, 2);
  const AlarmStats& estop = r.metrics.alarms[static_cast<int>(connect::AlarmCause::EmergencyStop)];
  EXPECT_EQ(estop.events, 2);
  EXPECT_EQ(estop.worst, connect::Alarm::Stop);
  EXPECT_TRUE(r.metrics.connected);
  EXPECT_EQ(r.metrics.limit_violations, 0);
}

TEST(Connection, ADeploymentThatNeverReachesItsTargetTimesOut) {
  // The full-scale arm cannot follow the reference sea (its joints are too slow): deploying
  // never ends by itself. The timeout stops the arm with a named alarm, and the pursuit error
  // is undefined, with the reason, not 0.
  ConnectionScenario s = builtin_connection_scenario("dcma-reference-sea");
  s.procedure.timeouts.deploying_s = 60.0;
  s.procedure.clearance_stops = false;  // (with them, the clearance monitor stops it first)
  s.procedure.clearance_retreats = false;  // (with it, the stopped arm retreats to park)
  s.duration_s = 120.0;
  const ConnectionResult r = run_connection(s);
  const ConnectionMetrics& m = r.metrics;
  EXPECT_EQ(m.final_phase, "stopped");
  EXPECT_EQ(m.stops, 1);
  const AlarmStats& timeout = m.alarms[static_cast<int>(connect::AlarmCause::PhaseTimeout)];
  EXPECT_EQ(timeout.events, 1);
  EXPECT_GT(timeout.value, 60.0);
  EXPECT_EQ(timeout.threshold, 60.0);
  EXPECT_EQ(count_events(r, "alarm stop phase_timeout: "), 1u);
  EXPECT_FALSE(m.pursuit_error_max_m.has_value());
  EXPECT_FALSE(m.coupler_error_at_clamp_m.has_value());
  EXPECT_NE(m.undefined_reasons.at("pursuit_error_max_m").find("never reached pursuit"),
            std::string::npos);
  const std::string json = connection_metrics_json(r);
  EXPECT_NE(json.find("\"pursuit_error_max_m\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"phase_timeout\""), std::string::npos) << json;
}

TEST(Connection, ShorterControllerPeriodStillConnects) {
  // T_p is a time (0.81 s), not a count of cycles: at T_e = 10 ms it is 81 cycles, and the
  // relative speed is measured between total-station samples, not cycles.
  ConnectionScenario s = builtin_connection_scenario("dcma-sine");
  s.controller_period_s = 0.01;
  EXPECT_EQ(s.planning_steps(), 81);
  const ConnectionResult r = run_connection(s);
  EXPECT_TRUE(r.metrics.connected);
  EXPECT_EQ(r.metrics.stops, 0);
  EXPECT_EQ(r.metrics.limit_violations, 0);
}

void expect_invalid(const ConnectionScenario& s, const std::string& needle) {
  mla::test::expect_invalid_argument([&] { s.validate(); }, needle);
}

TEST(Connection, InconsistentScenariosAreRefusedBeforeTheRun) {
  ConnectionScenario s = builtin_connection_scenario("dcma-sine");
  s.arm = "olaf";  // the DCMA's manifold for the OLAF
  expect_invalid(s, "outside the flanging area of arm 'olaf'");
  EXPECT_THROW((void)run_connection(s), std::invalid_argument);
  s = builtin_connection_scenario("dcma-sine");
  s.controller_period_s = 0.025;  // 0.81 s is 32.4 cycles
  expect_invalid(s, "not a whole number of controller periods");
  s = builtin_connection_scenario("dcma-sine");
  s.faults = {{.kind = FaultKind::EmergencyStop, .phase = "persuit"}};
  expect_invalid(s, "phase 'persuit' is not a phase");
  s.faults = {{.kind = FaultKind::TotalStationDropout, .at_s = 60.0, .duration_s = 0.0}};
  expect_invalid(s, "duration_s = 0");
  s.faults = {{.kind = FaultKind::ImuFrozen, .at_s = 60.0, .phase = "approach"}};
  expect_invalid(s, "one trigger");
  s.faults = {{.kind = FaultKind::ImuFrozen}};
  expect_invalid(s, "no trigger");
  s.faults = {{.kind = FaultKind::ImuFrozen, .at_s = 5.0, .after_s = 2.0}};
  expect_invalid(s, "after_s = 2");
  s.faults = {{.kind = FaultKind::EmergencyStop, .at_s = 5.0, .duration_s = 2.0}};
  expect_invalid(s, "does not apply to an emergency stop");
  s.faults.clear();
  s.procedure.timeouts.deploying_s = 0.0;
  expect_invalid(s, "timeouts.deploying_s");
}

TEST(Connection, AModelForAnotherScaleIsRefused) {
  const kin::ArmModel olaf = kin::load_builtin_loading_arm("olaf");
  const ConnectionScenario full = builtin_connection_scenario("dcma-sine");
  const ConnectionScenario quarter = builtin_connection_scenario("olaf-sine");
  predict::PredictorShape shape;
  shape.tn_s = 0.8;  // full scale
  const auto dcma_model = train_motion_predictor(*full.motion, predict::PredictorKind::Linear, shape, 3000.0);
  try {
    check_model_for_arm(*dcma_model, olaf, "full.json");
    ADD_FAILURE() << "a full-scale model accepted for the OLAF";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("T_n = 0.8 s"), std::string::npos) << e.what();
  }
  shape.tn_s = 0.4;  // the OLAF's T_n, but trained on the DCMA's manifold
  const auto misplaced = train_motion_predictor(*full.motion, predict::PredictorKind::Linear, shape, 3000.0);
  EXPECT_THROW(check_model_for_arm(*misplaced, olaf, "misplaced.json"), std::invalid_argument);
  const auto good = train_motion_predictor(*quarter.motion, predict::PredictorKind::Linear, shape, 3000.0);
  EXPECT_NO_THROW(check_model_for_arm(*good, olaf, "olaf.json"));
}

TEST(Connection, DeterministicForASeed) {
  ConnectionScenario a = builtin_connection_scenario("dcma-sine", 3);
  ConnectionScenario b = builtin_connection_scenario("dcma-sine", 3);
  a.duration_s = b.duration_s = 120.0;
  const ConnectionResult ra = run_connection(a), rb = run_connection(b);
  ASSERT_EQ(ra.series.t.size(), rb.series.t.size());
  for (std::size_t i = 0; i < ra.series.t.size(); ++i) {
    ASSERT_EQ(ra.series.coupler_error_m[i], rb.series.coupler_error_m[i]) << i;
  }
}

TEST(ConnectionReport, SelfContainedPageWithItsFigures) {
  ConnectionScenario s = builtin_connection_scenario("olaf-sine");
  const ConnectionResult r = run_connection(s);
  const std::string html = connection_report_html(r);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  std::size_t svgs = 0;
  for (std::size_t p = html.find("<svg"); p != std::string::npos; p = html.find("<svg", p + 1)) ++svgs;
  EXPECT_EQ(svgs, 6u);  // distances, joints, joint tracking, clearance, closest approach, arm views
  EXPECT_NE(html.find("Joint tracking"), std::string::npos);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));  // no external resource
  EXPECT_EQ(html.find("src="), std::string::npos);
  EXPECT_NE(html.find("clamped"), std::string::npos);
}

}  // namespace
}  // namespace mla::sim

namespace mla::sim {
namespace {

// The clearance in the loop: recorded every cycle (the run's smallest, where, per phase), with
// the controller's own view (its estimate, the stop distance, the closing) beside it. The
// default monitor lets the sine experiment connect without a clearance stop (the deployment
// slows down near the manifold instead, and the tracking arm's closing is judged on where the
// target takes it). On the reference sea, where the joints cannot follow, it stops the arm
// while the stop still ends clear, then retreats the stopped arm as the LNGC heaves toward it,
// jerk-limited (no limit violation).
TEST(Connection, TheClearanceMonitorStopsAndRetreats) {
  const ConnectionResult watched = run_connection(builtin_connection_scenario("dcma-sine"));
  const ClearanceStats& c = watched.metrics.clearance;
  ASSERT_TRUE(c.monitored);
  const ConnectionSeries& series = watched.series;
  ASSERT_EQ(series.clearance_m.size(), series.t.size());
  ASSERT_EQ(series.clearance_estimate_m.size(), series.t.size());
  ASSERT_EQ(series.clearance_stop_distance_m.size(), series.t.size());
  ASSERT_EQ(series.clearance_closing_m.size(), series.t.size());
  EXPECT_EQ(*std::min_element(series.clearance_m.begin(), series.clearance_m.end()), c.minimum_m);
  EXPECT_GT(watched.metrics.phases[static_cast<int>(connect::Phase::Parked)].clearance_min_m, 5.0);
  EXPECT_TRUE(watched.metrics.connected);
  EXPECT_GT(c.minimum_m, 0.05);
  EXPECT_EQ(watched.metrics.stops, 0);
  EXPECT_EQ(watched.metrics.alarms[static_cast<int>(connect::AlarmCause::Clearance)].worst,
            connect::Alarm::Warning);  // warned, never stopped
  // The controller's estimate follows the true clearance (1 mm total-station noise, 0.1 s of
  // latency, the encoders' noise) in the pursuit.
  double worst_estimate_error = 0.0;
  for (std::size_t i = 0; i < series.t.size(); ++i) {
    if (series.phase[i] != static_cast<int>(connect::Phase::Pursuit)) continue;
    worst_estimate_error = std::max(worst_estimate_error,
                                    std::fabs(series.clearance_estimate_m[i] - series.clearance_m[i]));
  }
  EXPECT_LT(worst_estimate_error, 0.05);
  const ConnectionResult stopped = run_connection(builtin_connection_scenario("dcma-reference-sea"));
  bool stop = false, retreat = false;
  for (const ConnectionEvent& e : stopped.events) {
    stop = stop || e.what.rfind("alarm stop clearance", 0) == 0;
    retreat = retreat || e.what.find("retreat: the manifold approaches the stopped arm") != std::string::npos;
  }
  std::printf("clearance: dcma-sine %.3f m (%s, %s; estimate within %.3f m), reference sea %.3f m,"
              " stop %d, retreat %d\n",
              c.minimum_m, to_string(c.part), c.obstacle.c_str(), worst_estimate_error,
              stopped.metrics.clearance.minimum_m, stop, retreat);
  EXPECT_TRUE(stop);
  EXPECT_TRUE(retreat);
  // The stop ends before contact (the stop level counts the manifold's motion over the stop),
  // and the retreat keeps the arm clear.
  for (const connect::Phase p : {connect::Phase::Stopping, connect::Phase::Stopped,
                                 connect::Phase::Returning}) {
    EXPECT_GT(stopped.metrics.phases[static_cast<int>(p)].clearance_min_m, 0.0) << to_string(p);
  }
  EXPECT_EQ(stopped.metrics.limit_violations, 0);
  EXPECT_EQ(stopped.metrics.final_phase, "parked");
}

// A stop during the approach leaves the coupler a few centimetres from the flange, inside the
// no-go volume it entered to connect. The retreat backs it straight out to the pursuit distance
// before rising (rising at once swept it up the flange's face: 6 cm into the flange on a seed
// that stopped there), and the no-go volume is not counted while it backs out.
TEST(Connection, AStopDuringTheApproachBacksOutBeforeRising) {
  const ConnectionResult r = run_connection(builtin_connection_scenario("olaf-followable-sea", 1002));
  bool stopped_in_approach = false, retreat = false;
  for (const ConnectionEvent& e : r.events) {
    stopped_in_approach = stopped_in_approach || e.what.rfind("phase approach -> stopping", 0) == 0;
    retreat = retreat || e.what.find("retreat: the manifold approaches the stopped arm") != std::string::npos;
  }
  ASSERT_TRUE(stopped_in_approach) << "seed 1002 no longer stops in the approach: choose another";
  EXPECT_TRUE(retreat);
  EXPECT_GT(r.metrics.clearance.minimum_m, 0.0);
  EXPECT_EQ(r.metrics.clearance.coupler_no_go_depth_max_m, 0.0);
  EXPECT_EQ(r.metrics.limit_violations, 0);
  EXPECT_EQ(r.metrics.final_phase, "parked");
}

}  // namespace
}  // namespace mla::sim
