// The connection procedure: the whole sequence, every refused command with its reason, the
// emergency stop from every moving phase, the staged envelope alarms with their causes, values
// and thresholds, the phase timeouts, the drive fault, the watchdogs; update() does not
// allocate.
#include "mla/connect/procedure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "../alloc_counter.hpp"

namespace mla::connect {
namespace {

constexpr double kDt = 0.03;

// Steps the procedure with a plant that is always on target unless told otherwise.
struct Harness {
  explicit Harness(const ProcedureOptions& options = {}) : procedure(options) {}
  Procedure procedure;
  double t = 0.0;
  CycleInput in;
  CycleOutput out;

  CycleOutput step(Command c = Command::None) {
    in.time_s = t;
    in.command = c;
    out = procedure.update(in);
    t += kDt;
    return out;
  }
  void run_until(Phase p, double max_s = 300.0) {
    const double end = t + max_s;
    while (procedure.phase() != p && t < end) step();
    ASSERT_EQ(procedure.phase(), p) << "stuck in " << to_string(procedure.phase());
  }
};

TEST(Procedure, FullConnectionAndDisconnectionSequence) {
  Harness h;
  EXPECT_EQ(h.step().phase, Phase::Parked);
  EXPECT_EQ(h.step(Command::Deploy).phase, Phase::Deploying);
  EXPECT_TRUE(h.out.track_target);
  EXPECT_DOUBLE_EQ(h.out.target_distance_m, 1.0);
  h.in.coupler_error_m = 0.2;  // still travelling
  for (int i = 0; i < 200; ++i) EXPECT_EQ(h.step().phase, Phase::Deploying);
  h.in.coupler_error_m = 0.01;  // reached: pursuit after the hold time
  h.run_until(Phase::Pursuit, 3.0);
  EXPECT_EQ(h.step(Command::Approach).phase, Phase::Approach);
  // d_p decreases smoothly (jerk-limited) to its final value.
  double last = h.out.target_distance_m, last_v = 0.0;
  while (!h.out.ready_to_flange && h.t < 100.0) {
    h.step();
    const double v = (h.out.target_distance_m - last) / kDt;
    EXPECT_LE(v, 1e-12);
    EXPECT_LE(std::fabs(v), 0.1 + 1e-9);
    EXPECT_LE(std::fabs(v - last_v), 0.05 * kDt + 1e-9);
    last = h.out.target_distance_m;
    last_v = v;
  }
  ASSERT_TRUE(h.out.ready_to_flange);
  EXPECT_NEAR(h.out.target_distance_m, 0.03, 1e-12);
  EXPECT_EQ(h.step(Command::Flange).phase, Phase::Flanging);
  h.run_until(Phase::Clamped, 60.0);
  EXPECT_TRUE(h.out.clamp_closed);
  EXPECT_TRUE(h.out.freewheel);
  EXPECT_FALSE(h.out.track_target);
  EXPECT_NEAR(h.out.target_distance_m, 0.0, 1e-12);
  EXPECT_EQ(h.step(Command::Disconnect).phase, Phase::Disconnecting);
  EXPECT_FALSE(h.out.freewheel);  // the drive follows the manifold while the coupler opens
  EXPECT_TRUE(h.out.track_target);
  EXPECT_TRUE(h.out.clamp_closed);
  h.run_until(Phase::Returning, 120.0);
  EXPECT_FALSE(h.out.clamp_closed);
  EXPECT_TRUE(h.out.go_to_park);
  h.in.at_park = true;
  EXPECT_EQ(h.step().phase, Phase::Parked);
}

TEST(Procedure, CommandsNotAllowedAreRefusedWithAReason) {
  Harness h;
  for (Command c : {Command::Approach, Command::Flange, Command::Disconnect, Command::Park,
                    Command::EmergencyStop, Command::Resume, Command::Retreat, Command::Stop}) {
    const CycleOutput o = h.step(c);
    EXPECT_TRUE(o.command_refused) << to_string(c);
    EXPECT_EQ(o.phase, Phase::Parked);
    EXPECT_NE(std::string(o.reason), "") << to_string(c);
  }
  h.step(Command::Deploy);
  h.in.coupler_error_m = 0.0;
  h.run_until(Phase::Pursuit);
  EXPECT_TRUE(h.step(Command::Flange).command_refused);  // not before the approach
  h.step(Command::Approach);
  const CycleOutput early = h.step(Command::Flange);  // the approach has not finished
  EXPECT_TRUE(early.command_refused);
  EXPECT_NE(std::string(early.reason).find("final distance"), std::string::npos);
  EXPECT_TRUE(h.step(Command::Deploy).command_refused);
}

// Each moving phase, reached by the operator's commands from parked.
void drive_to(Harness& h, Phase target) {
  h.step(Command::Deploy);
  h.in.coupler_error_m = 0.0;
  if (target != Phase::Deploying) h.run_until(Phase::Pursuit);
  if (target == Phase::Returning) h.step(Command::Park);
  if (target == Phase::Approach || target == Phase::Flanging || target == Phase::Disconnecting) {
    h.step(Command::Approach);
    while (!h.out.ready_to_flange) h.step();
    if (target != Phase::Approach) h.step(Command::Flange);
    if (target == Phase::Disconnecting) {
      h.run_until(Phase::Clamped);
      h.step(Command::Disconnect);
      while (h.out.clamp_closed) h.step();  // the clamp open: the arm moves by itself
    }
  }
}

TEST(Procedure, EmergencyStopFromEveryMovingPhase) {
  for (Phase target : {Phase::Deploying, Phase::Pursuit, Phase::Approach, Phase::Flanging,
                       Phase::Disconnecting, Phase::Returning}) {
    Harness h;
    drive_to(h, target);
    ASSERT_EQ(h.procedure.phase(), target);
    const CycleOutput o = h.step(Command::EmergencyStop);
    EXPECT_EQ(o.phase, Phase::Stopping) << to_string(target);
    EXPECT_TRUE(o.stop);
    EXPECT_FALSE(o.track_target);
    h.in.joints_at_rest = true;
    EXPECT_EQ(h.step().phase, Phase::Stopped);
    EXPECT_EQ(h.step(Command::Resume).phase, Phase::Deploying);
  }
}

TEST(Procedure, OperatorStopFromEveryMovingPhaseRaisesNoAlarm) {
  for (Phase target : {Phase::Deploying, Phase::Pursuit, Phase::Approach, Phase::Flanging,
                       Phase::Disconnecting, Phase::Returning}) {
    Harness h;
    drive_to(h, target);
    ASSERT_EQ(h.procedure.phase(), target);
    const CycleOutput o = h.step(Command::Stop);
    EXPECT_FALSE(o.command_refused) << to_string(target);
    EXPECT_EQ(o.phase, Phase::Stopping) << to_string(target);
    EXPECT_TRUE(o.stop);
    EXPECT_EQ(o.alarm, Alarm::None) << to_string(target);
    EXPECT_FALSE(o.release_request);
    h.in.joints_at_rest = true;
    EXPECT_EQ(h.step().phase, Phase::Stopped);
    EXPECT_TRUE(h.step(Command::Stop).command_refused);  // nothing left to stop
    EXPECT_EQ(h.step(Command::Resume).phase, Phase::Deploying);
  }
}

TEST(Procedure, OperatorStopIsRefusedWhenClamped) {
  Harness h;
  drive_to(h, Phase::Flanging);
  h.run_until(Phase::Clamped);
  const CycleOutput o = h.step(Command::Stop);
  EXPECT_TRUE(o.command_refused);
  EXPECT_EQ(o.phase, Phase::Clamped);
  EXPECT_TRUE(o.clamp_closed);
  EXPECT_NE(std::string(o.reason).find("emergency stop"), std::string::npos) << o.reason;
}

TEST(Procedure, EmergencyStopWhenClampedRequestsTheRelease) {
  Harness h;
  h.step(Command::Deploy);
  h.run_until(Phase::Pursuit);
  h.step(Command::Approach);
  while (!h.out.ready_to_flange) h.step();
  h.step(Command::Flange);
  h.run_until(Phase::Clamped);
  const CycleOutput o = h.step(Command::EmergencyStop);
  EXPECT_TRUE(o.release_request);
  EXPECT_FALSE(o.clamp_closed);
  EXPECT_EQ(o.alarm, Alarm::EmergencyRelease);
}

TEST(Procedure, StagedEnvelopeAlarms) {
  Harness h;
  h.step(Command::Deploy);
  h.run_until(Phase::Pursuit);
  h.step(Command::Approach);
  h.in.coupler_error_m = 0.06;  // beyond the warning level
  EXPECT_EQ(h.step().alarm, Alarm::Warning);
  EXPECT_EQ(h.procedure.phase(), Phase::Approach);
  h.in.coupler_error_m = 0.12;  // beyond the stop level
  const CycleOutput stop = h.step();
  EXPECT_EQ(stop.alarm, Alarm::Stop);
  EXPECT_EQ(stop.phase, Phase::Stopping);
  // Joint margin while clamped: warning, then release request.
  Harness c;
  c.step(Command::Deploy);
  c.run_until(Phase::Pursuit);
  c.step(Command::Approach);
  while (!c.out.ready_to_flange) c.step();
  c.step(Command::Flange);
  c.run_until(Phase::Clamped);
  c.in.joint_margin_rad = 0.05;
  EXPECT_EQ(c.step().alarm, Alarm::Warning);
  c.in.joint_margin_rad = 0.01;
  const CycleOutput release = c.step();
  EXPECT_EQ(release.alarm, Alarm::EmergencyRelease);
  EXPECT_TRUE(release.release_request);
  // Relative speed during the approach.
  Harness s;
  s.step(Command::Deploy);
  s.run_until(Phase::Pursuit);
  s.step(Command::Approach);
  s.in.relative_speed_m_s = 2.0;
  EXPECT_EQ(s.step().phase, Phase::Stopping);
}

// Clearance, on the arm's closing relative to its surroundings: a warning within
// clearance_warning_m of what the closing would use up over a stop, the stop level within
// clearance_stop_m of it; there the arm stops when the stop ends clear, and otherwise retreats
// to park at once; a stopped arm retreats when the manifold comes at it; only warnings while
// returning.
TEST(Procedure, StagedClearanceAlarmsTheStopAndTheRetreat) {
  Harness h;  // the defaults: warning 0.3 m, stop 0.1 m over the closing; stops and retreats on
  h.step(Command::Deploy);
  h.in.clearance_closing_m = 0.5;
  h.in.clearance_stop_distance_m = 0.2;  // a stop begun now would leave 0.39 m of 0.59 m
  h.in.clearance_m = 0.81;  // > 0.5 + 0.3: clear
  EXPECT_EQ(h.step().alarms[static_cast<int>(AlarmCause::Clearance)].level, Alarm::None);
  h.in.clearance_m = 0.7;  // within the warning level (0.8 m)
  const CycleOutput w = h.step();
  const AlarmCondition& cw = w.alarms[static_cast<int>(AlarmCause::Clearance)];
  EXPECT_EQ(cw.level, Alarm::Warning);
  EXPECT_EQ(cw.value, 0.7);
  EXPECT_DOUBLE_EQ(cw.threshold, 0.8);
  EXPECT_EQ(h.procedure.phase(), Phase::Deploying);
  h.in.clearance_m = 0.59;  // within the stop level (0.6 m); the stop ends 0.39 m clear: stop
  const CycleOutput s = h.step();
  EXPECT_EQ(s.alarm, Alarm::Stop);
  EXPECT_EQ(s.alarm_cause, AlarmCause::Clearance);
  EXPECT_DOUBLE_EQ(s.alarms[static_cast<int>(AlarmCause::Clearance)].threshold, 0.6);
  EXPECT_EQ(s.phase, Phase::Stopping);
  EXPECT_TRUE(s.stop);
  h.in.joints_at_rest = true;
  h.in.clearance_m = 2.0;  // the arm at rest, clear
  h.run_until(Phase::Stopped);
  h.step();
  EXPECT_EQ(h.procedure.phase(), Phase::Stopped);
  // The stopped arm: the manifold comes at it (within the larger reach, 0.5 m, plus the stop
  // level) -> retreat to park, warnings only on the way.
  h.in.clearance_m = 0.61;
  EXPECT_EQ(h.step().phase, Phase::Stopped);
  h.in.clearance_m = 0.59;
  const CycleOutput r = h.step();
  EXPECT_EQ(r.phase, Phase::Returning);
  EXPECT_TRUE(r.go_to_park);
  EXPECT_FALSE(r.stop);
  EXPECT_STREQ(r.reason, "retreat: the manifold approaches the stopped arm");
  h.in.clearance_m = 0.2;
  const CycleOutput rr = h.step();
  EXPECT_EQ(rr.phase, Phase::Returning);  // no stop in the middle of the retreat
  EXPECT_EQ(rr.alarms[static_cast<int>(AlarmCause::Clearance)].level, Alarm::Warning);
  h.in.at_park = true;
  EXPECT_EQ(h.step().phase, Phase::Parked);

  // Near a moving manifold a stop would not end clear (the stop uses up more than the
  // clearance less the stop level): the arm retreats at once instead; a tracking arm that
  // does not close keeps going, whatever a stop would leave.
  Harness near;
  near.step(Command::Deploy);
  near.in.clearance_stop_distance_m = 0.55;
  near.in.clearance_closing_m = 0.0;
  near.in.clearance_m = 0.4;  // a stop would end inside, but the arm is not closing: no alarm
  EXPECT_EQ(near.step().alarms[static_cast<int>(AlarmCause::Clearance)].level, Alarm::None);
  EXPECT_EQ(near.procedure.phase(), Phase::Deploying);
  near.in.clearance_closing_m = 0.35;
  const CycleOutput nr = near.step();  // 0.4 <= 0.35 + 0.1, and 0.4 - 0.55 < 0.1: retreat
  EXPECT_EQ(nr.alarms[static_cast<int>(AlarmCause::Clearance)].level, Alarm::Stop);
  EXPECT_EQ(nr.phase, Phase::Returning);
  EXPECT_TRUE(nr.go_to_park);
  EXPECT_STREQ(nr.reason, "retreat: the clearance closes and no stop would end clear");
  // Where the retreat is not allowed (clearance_retreats off, a stale sensor) the arm stops.
  const auto acts = [](const ProcedureOptions& o, bool stale) {
    Harness p(o);
    p.step(Command::Deploy);
    if (stale) p.in.sensors[1] = SensorStatus::Stale;  // the IMU: a stop alarm of its own too
    p.in.clearance_stop_distance_m = 0.55;
    p.in.clearance_closing_m = 0.35;
    p.in.clearance_m = 0.4;
    return p.step().phase;
  };
  ProcedureOptions no_retreat;
  no_retreat.clearance_retreats = false;
  EXPECT_EQ(acts(no_retreat, false), Phase::Stopping);
  EXPECT_EQ(acts(ProcedureOptions{}, true), Phase::Stopping);
  EXPECT_EQ(acts(ProcedureOptions{}, false), Phase::Returning);

  // Without clearance stops the stop level warns, with its threshold; a stopped arm (here by
  // the joint-margin alarm) still retreats when the manifold comes at it (clearance_retreats),
  // and stays where it is without it, after the operator's emergency stop, and with a stale
  // sensor.
  ProcedureOptions warn_only;
  warn_only.clearance_stops = false;
  Harness warn(warn_only);
  warn.step(Command::Deploy);
  warn.in.clearance_closing_m = 0.5;
  warn.in.clearance_m = 0.59;
  const CycleOutput ws = warn.step();
  EXPECT_EQ(ws.alarm, Alarm::Warning);
  EXPECT_DOUBLE_EQ(ws.alarms[static_cast<int>(AlarmCause::Clearance)].threshold, 0.6);
  EXPECT_EQ(ws.phase, Phase::Deploying);
  warn.in.clearance_m = 2.0;
  const double margin = warn.in.joint_margin_rad;
  warn.in.joint_margin_rad = 0.01;  // below the joint margin's stop level (0.02 rad)
  EXPECT_EQ(warn.step().phase, Phase::Stopping);
  warn.in.joint_margin_rad = margin;
  warn.in.joints_at_rest = true;
  warn.run_until(Phase::Stopped);
  warn.in.clearance_m = 0.61;  // beyond the stop level (0.6 m): the stopped arm waits
  EXPECT_EQ(warn.step().phase, Phase::Stopped);
  warn.in.clearance_m = 0.2;
  const CycleOutput wr = warn.step();
  EXPECT_EQ(wr.phase, Phase::Returning);
  EXPECT_STREQ(wr.reason, "retreat: the manifold approaches the stopped arm");
  const auto stays_stopped = [](const ProcedureOptions& o, bool emergency, bool stale) {
    Harness p(o);
    p.step(Command::Deploy);
    if (emergency) {
      p.step(Command::EmergencyStop);
    } else {
      p.in.joint_margin_rad = 0.01;
      p.step();
      p.in.joint_margin_rad = 1.0;
    }
    p.in.joints_at_rest = true;
    p.run_until(Phase::Stopped);
    if (stale) p.in.sensors[0] = SensorStatus::Stale;
    p.in.clearance_stop_distance_m = 0.5;
    p.in.clearance_m = 0.2;
    const CycleOutput out = p.step();
    EXPECT_EQ(out.alarms[static_cast<int>(AlarmCause::Clearance)].level, Alarm::Warning);
    return out.phase == Phase::Stopped;
  };
  EXPECT_TRUE(stays_stopped(no_retreat, false, false));
  EXPECT_TRUE(stays_stopped(ProcedureOptions{}, true, false));
  EXPECT_TRUE(stays_stopped(ProcedureOptions{}, false, true));
  EXPECT_FALSE(stays_stopped(ProcedureOptions{}, false, false));
}

// Disconnecting, the drive follows the manifold while the clamp opens (no freewheel); a stop
// asked for while the clamp is still closed returns the arm to freewheel, clamped, and the
// emergency stop then requests the release.
TEST(Procedure, TheDisconnectionEngagesTheDriveBeforeTheClampOpens) {
  const auto clamped = [] {
    auto h = std::make_unique<Harness>();
    h->step(Command::Deploy);
    h->in.coupler_error_m = 0.0;
    h->run_until(Phase::Pursuit);
    h->step(Command::Approach);
    while (!h->out.ready_to_flange && h->t < 200.0) h->step();
    h->step(Command::Flange);
    h->run_until(Phase::Clamped);
    return h;
  };
  auto h = clamped();
  EXPECT_TRUE(h->out.freewheel);
  const CycleOutput d = h->step(Command::Disconnect);
  EXPECT_EQ(d.phase, Phase::Disconnecting);
  EXPECT_TRUE(d.track_target);
  EXPECT_FALSE(d.freewheel);
  EXPECT_TRUE(d.clamp_closed);
  EXPECT_DOUBLE_EQ(d.target_distance_m, 0.0);
  const CycleOutput refused = h->step(Command::Stop);
  EXPECT_TRUE(refused.command_refused);
  h->in.joint_margin_rad = 0.01;  // a stop level while the clamp is closed: back to freewheel
  const CycleOutput back = h->step();
  EXPECT_EQ(back.phase, Phase::Clamped);
  EXPECT_TRUE(back.freewheel);
  EXPECT_TRUE(back.clamp_closed);
  EXPECT_STREQ(back.reason, "stop while the clamp is closed: back to freewheel, clamped");
  h->in.joint_margin_rad = 1.0;
  // The whole disconnection: the clamp opens after unclamp_time_s, then d_p grows.
  h = clamped();
  h->step(Command::Disconnect);
  while (h->out.clamp_closed && h->t < 400.0) {
    EXPECT_TRUE(h->out.track_target);
    EXPECT_FALSE(h->out.freewheel);
    h->step();
  }
  EXPECT_EQ(h->out.phase, Phase::Disconnecting);
  h->run_until(Phase::Returning);
  // The emergency stop while the clamp is closed releases the coupler.
  h = clamped();
  h->step(Command::Disconnect);
  const CycleOutput e = h->step(Command::EmergencyStop);
  EXPECT_TRUE(e.release_request);
  EXPECT_FALSE(e.clamp_closed);
  EXPECT_EQ(e.phase, Phase::Stopping);
  EXPECT_EQ(e.alarms[static_cast<int>(AlarmCause::EmergencyStop)].level, Alarm::EmergencyRelease);
}

TEST(Procedure, EveryAlarmNamesItsCauseValueAndThreshold) {
  Harness h;
  h.step(Command::Deploy);
  h.run_until(Phase::Pursuit);
  h.step(Command::Approach);
  h.in.coupler_error_m = 0.06;
  h.in.relative_speed_m_s = 0.7;
  const CycleOutput w = h.step();
  const AlarmCondition& e = w.alarms[static_cast<int>(AlarmCause::CouplerError)];
  EXPECT_EQ(e.level, Alarm::Warning);
  EXPECT_EQ(e.value, 0.06);
  EXPECT_EQ(e.threshold, 0.05);
  const AlarmCondition& v = w.alarms[static_cast<int>(AlarmCause::RelativeSpeed)];
  EXPECT_EQ(v.level, Alarm::Warning);
  EXPECT_EQ(v.value, 0.7);
  EXPECT_EQ(v.threshold, 0.5);
  EXPECT_EQ(w.alarm, Alarm::Warning);
  EXPECT_EQ(w.alarm_cause, AlarmCause::CouplerError);  // the first cause of the worst level
  h.in.coupler_error_m = 0.0;
  h.in.joint_margin_rad = 0.01;
  const CycleOutput s = h.step();
  EXPECT_EQ(s.alarm, Alarm::Stop);
  EXPECT_EQ(s.alarm_cause, AlarmCause::JointMargin);
  EXPECT_EQ(s.alarms[static_cast<int>(AlarmCause::JointMargin)].threshold, 0.02);
  EXPECT_EQ(s.alarms[static_cast<int>(AlarmCause::CouplerError)].level, Alarm::None);
  // A sensor: which one, and its status.
  Harness t;
  t.step(Command::Deploy);
  t.in.sensors[static_cast<int>(Sensor::Imu)] = SensorStatus::Stale;
  const CycleOutput st = t.step();
  EXPECT_EQ(st.alarm_cause, AlarmCause::Imu);
  EXPECT_EQ(static_cast<SensorStatus>(st.alarms[static_cast<int>(AlarmCause::Imu)].value),
            SensorStatus::Stale);
  EXPECT_EQ(st.phase, Phase::Stopping);
  for (int c = 0; c < kAlarmCauseCount; ++c) {
    EXPECT_STRNE(to_string(static_cast<AlarmCause>(c)), "?");
  }
}

TEST(Procedure, PhasesThatDoNotEndTimeOutWithAStop) {
  ProcedureOptions options;
  options.timeouts.deploying_s = 10.0;
  Harness h(options);
  h.in.coupler_error_m = 1.0;  // never reaches the target
  h.step(Command::Deploy);
  CycleOutput out;
  while (h.procedure.phase() == Phase::Deploying && h.t < 20.0) out = h.step();
  EXPECT_EQ(out.phase, Phase::Stopping);
  EXPECT_NEAR(h.t, 10.0 + 2 * kDt, 2 * kDt);
  EXPECT_EQ(out.alarm, Alarm::Stop);
  EXPECT_EQ(out.alarm_cause, AlarmCause::PhaseTimeout);
  EXPECT_GT(out.alarms[static_cast<int>(AlarmCause::PhaseTimeout)].value, 10.0);
  EXPECT_EQ(out.alarms[static_cast<int>(AlarmCause::PhaseTimeout)].threshold, 10.0);
  EXPECT_NE(std::string(out.reason).find("deployment did not reach the target"), std::string::npos);
  // The approach waits for the operator once it is ready: no timeout then.
  options = {};
  options.timeouts.approach_s = 30.0;
  Harness a(options);
  a.step(Command::Deploy);
  a.run_until(Phase::Pursuit);
  a.step(Command::Approach);
  while (!a.out.ready_to_flange) a.step();
  ASSERT_LT(a.t, 30.0);
  while (a.t < 200.0) a.step();
  EXPECT_EQ(a.procedure.phase(), Phase::Approach);
  EXPECT_TRUE(a.out.ready_to_flange);
  // Without timeouts (+inf), deploying goes on.
  options = {};
  options.timeouts.deploying_s = std::numeric_limits<double>::infinity();
  Harness n(options);
  n.in.coupler_error_m = 1.0;
  n.step(Command::Deploy);
  while (n.t < 1000.0) n.step();
  EXPECT_EQ(n.procedure.phase(), Phase::Deploying);
}

TEST(Procedure, DriveFaultStopsTheArm) {
  Harness h;
  h.step(Command::Deploy);
  h.run_until(Phase::Pursuit);
  h.in.drive_fault = true;
  const CycleOutput out = h.step();
  EXPECT_EQ(out.phase, Phase::Stopping);
  EXPECT_EQ(out.alarm_cause, AlarmCause::DriveFault);
  h.in.drive_fault = false;
  h.in.joints_at_rest = true;
  h.run_until(Phase::Stopped);
}

TEST(Procedure, PhaseNames) {
  for (int i = 0; i < kPhaseCount; ++i) {
    Phase p{};
    ASSERT_TRUE(phase_from_string(to_string(static_cast<Phase>(i)), p));
    EXPECT_EQ(p, static_cast<Phase>(i));
  }
  Phase p{};
  EXPECT_FALSE(phase_from_string("persuit", p));
  EXPECT_FALSE(phase_from_string(nullptr, p));
}

TEST(Procedure, UpdateDoesNotAllocate) {
  Harness h;
  test::AllocationScope scope;
  h.step(Command::Deploy);
  h.run_until(Phase::Pursuit);
  h.step(Command::Approach);
  while (!h.out.ready_to_flange) h.step();
  h.step(Command::Flange);
  h.run_until(Phase::Clamped);
  h.step(Command::EmergencyStop);
  for (int k = 0; k < 100; ++k) h.step();
  EXPECT_EQ(scope.count(), 0);
}

TEST(Procedure, OutOfToleranceAtTheClampGoesBackToTheApproach) {
  ProcedureOptions options;
  options.clamp_tolerance_m = 0.04;  // tighter than the envelope's stop level (0.10 m)
  Harness h(options);
  h.step(Command::Deploy);
  h.run_until(Phase::Pursuit);
  h.step(Command::Approach);
  while (!h.out.ready_to_flange) h.step();
  h.step(Command::Flange);
  h.in.coupler_error_m = 0.07;  // inside the envelope, outside the clamp tolerance
  while (h.procedure.phase() == Phase::Flanging && h.t < 200.0) h.step();
  EXPECT_EQ(h.procedure.phase(), Phase::Approach);
  EXPECT_FALSE(h.out.clamp_closed);
  EXPECT_NE(std::string(h.out.reason).find("tolerance"), std::string::npos);
  h.in.coupler_error_m = 0.01;  // back in tolerance: the approach ends again, flanging clamps
  while (!h.out.ready_to_flange && h.t < 400.0) h.step();
  h.step(Command::Flange);
  h.run_until(Phase::Clamped);
}

TEST(Procedure, SensorFaultWhileTrackingStopsTheArm) {
  Harness h;
  h.step(Command::Deploy);
  h.run_until(Phase::Pursuit);
  h.in.sensors[0] = SensorStatus::Stale;
  const CycleOutput o = h.step();
  EXPECT_EQ(o.phase, Phase::Stopping);
  EXPECT_EQ(o.alarm, Alarm::Stop);
  EXPECT_FALSE(o.track_target);  // never toward a stale target
}

TEST(SensorWatchdog, StaleMissingAndOutliers) {
  SensorWatchdog w(0.3, 0.2);
  EXPECT_EQ(w.status(0.0), SensorStatus::Missing);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(w.measure(0.1 * i, {0.01 * i, 0.0, 0.0}), SensorStatus::Ok);
  EXPECT_EQ(w.status(0.95), SensorStatus::Ok);
  EXPECT_EQ(w.measure(1.0, {1.1, 0.0, 0.0}), SensorStatus::Outlier);  // a 1 m jump
  EXPECT_EQ(w.status(1.0), SensorStatus::Outlier);
  EXPECT_EQ(w.measure(1.1, {0.11, 0.0, 0.0}), SensorStatus::Ok);  // back on track
  EXPECT_EQ(w.status(1.5), SensorStatus::Stale);                  // 0.4 s without data
  EXPECT_EQ(w.measure(3.0, {5.0, 0.0, 0.0}), SensorStatus::Ok);  // restart after a gap
  EXPECT_EQ(w.measure(3.1, {std::numeric_limits<double>::quiet_NaN(), 0, 0}),
            SensorStatus::Outlier);
  EXPECT_EQ(w.outliers(), 2);
}

TEST(ProcedureOptions, TimeoutsMustBePositive) {
  ProcedureOptions o;
  o.timeouts.flanging_s = 0.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.timeouts.flanging_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.timeouts.flanging_s = std::numeric_limits<double>::infinity();
  EXPECT_NO_THROW(o.validate());
}

TEST(ProcedureOptions, ValidationNamesTheField) {
  ProcedureOptions o;
  o.final_distance_m = 2.0;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("final_distance_m"), std::string::npos);
  }
  o = ProcedureOptions{};
  o.distance_limits.j_max = -1.0;
  EXPECT_THROW(Procedure{o}, std::invalid_argument);
  o = ProcedureOptions{};
  o.clearance_warning_m = 0.1;  // below the stop margin
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("clearance_warning_m = 0.1"), std::string::npos) << e.what();
  }
  o = ProcedureOptions{};
  o.clearance_stop_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace mla::connect
