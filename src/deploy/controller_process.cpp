#include "mla/deploy/controller_process.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "mla/deploy/cycle_clock.hpp"
#include "mla/deploy/plc_mapping.hpp"
#include "mla/plc/client.hpp"
#include "mla/sea/pose.hpp"
#include "mla/sensorlink/imu.hpp"
#include "mla/sensorlink/total_station.hpp"
#include "mla/sim/connection_controller.hpp"
#include "mla/sim/connection_recorder.hpp"
#include "mla/hmi/feed.hpp"

namespace mla::deploy {

namespace {

// The PLC link's health: a failed exchange, or a heartbeat that has not moved for
// `limit` cycles.
class PlantWatch {
 public:
  explicit PlantWatch(int limit) : limit_(limit) {}
  // This cycle's exchange; true while the link is good.
  bool update(bool exchanged, std::uint16_t heartbeat) noexcept {
    if (exchanged && (!seen_ || heartbeat != last_)) {
      seen_ = true;
      last_ = heartbeat;
      still_ = 0;
    } else {
      ++still_;
    }
    return seen_ && still_ < limit_;
  }

 private:
  int limit_;
  bool seen_ = false;
  std::uint16_t last_ = 0;
  int still_ = 0;
};

}  // namespace

void ComputeHistogram::add(double seconds) noexcept {
  const double us = seconds * 1e6;
  const int bin = us >= kBins ? kBins : static_cast<int>(std::max(0.0, us));
  ++bins_[static_cast<std::size_t>(bin)];
  ++count_;
  max_s_ = std::max(max_s_, seconds);
}

double ComputeHistogram::quantile_s(double p) const noexcept {
  if (count_ == 0) return 0.0;
  const long rank = static_cast<long>(std::ceil(p * static_cast<double>(count_)));
  long seen = 0;
  for (int b = 0; b <= kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (seen >= std::max(1L, rank)) return b == kBins ? max_s_ : (b + 1) * 1e-6;
  }
  return max_s_;
}

namespace {

// A command from the screen while none can be taken: refused at once, with the reason.
void refuse_screen_command(hmi::LiveFeed* screen, double t_s, const char* reason) noexcept {
  if (screen != nullptr && screen->take_command(t_s) != connect::Command::None) {
    screen->report_command(true, reason);
  }
}

// The cycle as the operator's screen shows it: the controller's estimates (the manifold from the
// total station, the FLNG's attitude from the IMU), the encoders and the recorder's errors.
void screen_frame(const kin::ArmModel& arm, const sim::ConnectionController& controller,
                  const sim::ControllerCycle& cycle, const sim::ConnectionSeries& recorded,
                  const Eigen::Isometry3d& X_0m, const std::array<double, 4>& encoders_rad,
                  bool link_ok, hmi::Frame& f) noexcept {
  const connect::CycleOutput& out = cycle.status.procedure;
  f.t_s = recorded.t.back();
  f.phase = out.phase;
  f.phase_since_s = controller.phase_since_s();
  f.alarm = out.alarm;
  f.alarms = out.alarms;
  f.target_distance_m = cycle.status.target_distance_m;
  f.coupler_error_m = recorded.coupler_error_m.back();
  f.clearance_m = recorded.clearance_m.back();
  f.q_rad = encoders_rad;
  for (int j = 0; j < 4; ++j) f.ref_rad[j] = cycle.joints.reference[j].p;
  f.target_rad = cycle.status.q_target_rad;
  const std::array<double, 3>& att = controller.attitude_estimate();
  hmi::place_arm(arm, encoders_rad, {att[0], att[1], att[2]}, f);
  f.manifold_p_m = X_0m.translation();
  f.manifold_R = X_0m.rotation();
  f.ready_to_flange = out.ready_to_flange;
  f.clamp_closed = out.clamp_closed;
  f.freewheel = out.freewheel;
  f.plc_ok = link_ok;
  f.sensors_known = cycle.status.sensors_known;
  f.sensors = cycle.status.sensors;
  hmi::raise_sensor_alarms(f);
}

}  // namespace

sim::ConnectionResult run_controller(const ControllerConfig& config, const std::atomic<bool>& stop,
                                     ControllerRunStats& stats,
                                     const std::function<void(const std::string&)>& log,
                                     hmi::LiveFeed* screen) {
  const sim::ConnectionScenario& sc = config.scenario;
  auto say = [&](const std::string& line) {
    if (log) log(line);
  };
  if (config.real_time) stats.warnings = request_real_time(config.real_time_priority);
  const kin::ArmModel arm = sc.arm_model();
  // The manifold's nominal pose until the station's first sample.
  sim::ConnectionController controller(sc, nullptr, sim::pose_vector(sc.motion->at(0.0).X_0m));
  sim::ConnectionRecorder recorder(sc, arm);
  plc::PlcClient plc(config.plc.host, config.plc.port, config.register_map,
                     {config.plc_response_timeout_s, config.plc_reconnect_interval_s});
  // The station is asked kStationRequestsPerMeasurement times per measurement period: a new
  // measurement then waits at most that fraction of a period for its request (asked at its own
  // rate, it would wait up to a whole period more than in the simulation, where a measurement
  // arrives when it is made). A reply with the time stamp of the last one is the same
  // measurement, not a new sample.
  constexpr double kStationRequestsPerMeasurement = 3.0;
  sensorlink::TotalStationClient station(config.total_station,
                                         kStationRequestsPerMeasurement * sc.total_station.rate_hz,
                                         config.total_station_reply_timeout_s);
  double station_time_s = -std::numeric_limits<double>::infinity();  // of the last new sample
  sensorlink::ImuClient imu(config.imu, sc.imu.timeout_s);
  const double te = sc.controller_period_s;
  CycleClock clock(te, config.time_scale);
  PlantWatch watch(config.heartbeat_cycles);

  plc::PlantData plant;
  plc::ControllerData out;  // before the first cycle: alive, nothing commanded
  out.status = plc::ControllerStatus::Alive;
  bool link_ok = false, started = false, said_waiting = false;
  std::uint16_t heartbeat = 0;
  DeckButtons buttons;
  std::size_t printed = 0;
  hmi::Frame frame;  // the screen's, filled in place each cycle
  for (long k = 0; !stop.load(std::memory_order_relaxed); ++k) {
    const double t = static_cast<double>(k) * te;
    // The PLC: this cycle's write of the last command, and the plant's fresh data.
    ++heartbeat;
    out.heartbeat = heartbeat;
    const auto exchange_start = std::chrono::steady_clock::now();
    const plc::LinkStatus link = plc.exchange(out, plant);
    const auto compute_start = std::chrono::steady_clock::now();
    stats.exchange.add(std::chrono::duration<double>(compute_start - exchange_start).count());
    if (link != plc::LinkStatus::Ok) ++stats.plc_failures;
    const bool was_ok = link_ok;
    link_ok = watch.update(link == plc::LinkStatus::Ok, plant.heartbeat);
    if (was_ok && !link_ok) {
      ++stats.link_losses;
      say("PLC link lost at t = " + std::to_string(t) + " s: " +
          (link == plc::LinkStatus::Ok ? std::string("no new heartbeat")
                                       : std::string(plc::to_string(link)) + ": " + plc.last_error()));
    } else if (!was_ok && link_ok) {
      say("PLC link up at t = " + std::to_string(t) + " s");
    }
    if (link_ok && (plant.status & plc::PlantStatus::EndOfScenario) != 0) {
      stats.end_of_scenario = true;
      break;
    }
    if (!started) {
      if (!link_ok) {
        refuse_screen_command(screen, t, "the controller has no PLC link yet");
        // Said once, so that an operator watching a silent controller knows what it waits for.
        if (link != plc::LinkStatus::Ok && !said_waiting) {
          say("PLC link not up at t = " + std::to_string(t) + " s: " +
              std::string(plc::to_string(link)) + ": " + plc.last_error() + " (retrying)");
          said_waiting = true;
        }
        if (!clock.wait()) ++stats.deadline_misses;
        continue;  // nothing to hold yet: no command before the first plant data
      }
      controller.start_from(plant.encoder_rad);
      started = true;
    }
    // The sensors.
    sim::ControllerInput input;
    input.t_s = t;
    const double now = clock.now_s();
    if (station.poll(now) == sensorlink::TotalStationClient::Event::Sample &&
        station.latest().time_s != station_time_s) {
      station_time_s = station.latest().time_s;
      input.total_station = station.latest().pose;
    }
    if (imu.poll(now) == sensorlink::ImuClient::Event::Sample) input.imu = imu.latest().attitude_rad;
    input.encoders_rad = plant.encoder_rad;
    input.encoders_lost = !link_ok;
    // The deck's buttons (DeckButtons): none taken before the PLC link, the station and the
    // IMU have each answered once.
    const bool ready = link_ok && station.samples() > 0 && imu.samples() > 0;
    input.command = buttons.take(link_ok ? plant.buttons : buttons.acknowledged(), ready);
    // The operator's screen: its emergency stop before any deck button but the deck's own
    // emergency stop; another command only in a cycle without a deck button.
    bool from_screen = false;
    if (screen != nullptr) {
      const connect::Command wanted = screen->take_command(t);
      if (wanted != connect::Command::None) {
        if (!ready) {
          screen->report_command(true, "the controller's links have not all answered yet "
                                       "(PLC, total station, IMU)");
        } else if (input.command == connect::Command::None ||
                   (wanted == connect::Command::EmergencyStop &&
                    input.command != connect::Command::EmergencyStop)) {
          input.command = wanted;
          input.command_source = "operator's screen";
          from_screen = true;
        } else {
          screen->report_command(true, "a control deck button was taken in the same cycle");
        }
      }
    }
    input.process_fault = clock.misses_in_a_row() >= config.deadline_misses_to_stop
                              ? "deadline misses in a row"
                              : nullptr;
    const sim::ControllerCycle cycle = controller.cycle(input);
    // The procedure's events as they happen (phases, commands, alarms), for the operator.
    const std::vector<sim::ConnectionEvent>& events = controller.log().events;
    for (; printed < events.size(); ++printed) {
      say("t = " + std::to_string(events[printed].t_s) + " s: " + events[printed].what);
      if (screen != nullptr) screen->publish_event(events[printed]);
    }
    if (from_screen) {
      screen->report_command(cycle.status.procedure.command_refused, cycle.status.procedure.reason);
    }
    out = controller_data(cycle, heartbeat, buttons.acknowledged(), !link_ok);
    const std::array<double, 3>& att = controller.attitude_estimate();
    const Eigen::Isometry3d X_0m = sim::pose_from_vector(controller.manifold_estimate());
    recorder.record(t, cycle, X_0m, {att[0], att[1], att[2]}, plant.encoder_rad);
    if (screen != nullptr) {
      screen_frame(arm, controller, cycle, recorder.series(), X_0m, plant.encoder_rad, link_ok, frame);
      screen->publish(frame);
    }
    stats.compute.add(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - compute_start).count());
    ++stats.cycles;
    if (!clock.wait()) ++stats.deadline_misses;
  }
  // The last command: the joints hold (the PLC's watchdog closes the valves after us).
  stats.total_station_losses = station.losses();
  stats.total_station_garbage = station.garbage();
  stats.imu_losses = imu.losses();
  stats.imu_garbage = imu.garbage();
  sim::ConnectionResult result = recorder.finish();
  sim::merge_controller_log(result, controller.finish());
  return result;
}

}  // namespace mla::deploy
