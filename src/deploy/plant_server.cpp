#include "mla/deploy/plant_server.hpp"

#include <algorithm>
#include <cmath>

#include "mla/deploy/cycle_clock.hpp"
#include "mla/deploy/plc_mapping.hpp"
#include "mla/plc/client.hpp"
#include "mla/plc/server.hpp"
#include "mla/sensorlink/imu.hpp"
#include "mla/sensorlink/total_station.hpp"
#include "mla/sim/connection_plant.hpp"

namespace mla::deploy {

namespace {

// The command the plant acts on: the controller's last write, or, once it is older than the
// watchdog's timeout (or before any), the valves closed and the joints held where they are;
// a clamped arm stays compliant (freewheel), following the manifold it is clamped to.
sim::ControllerCycle command_or_hold(const plc::PlcServer& server, double now_s, double timeout_s,
                                     const std::array<double, 4>& angles, connect::Phase phase,
                                     bool* held) {
  const auto last = server.last_command();
  *held = !last || now_s - last->second > timeout_s;
  if (!*held) return controller_cycle(last->first);
  sim::ControllerCycle hold;
  for (int j = 0; j < 4; ++j) hold.joints.reference[j] = {angles[j], 0.0, 0.0, 0.0};
  hold.status.procedure.phase = phase;
  hold.status.procedure.freewheel =
      last && (last->first.status & plc::ControllerStatus::Freewheel) != 0;
  return hold;
}

}  // namespace

sim::ConnectionResult serve_plant(const sim::ConnectionScenario& sc,
                                  const PlantServerOptions& options,
                                  const std::atomic<bool>& stop, PlantServerStats& stats,
                                  const ListeningCallback& listening) {
  sc.validate();
  sim::ConnectionPlant plant(sc);
  plc::PlcServer server(options.host, options.modbus_port, options.register_map);
  sensorlink::TotalStationServer station(options.host,
                                         static_cast<std::uint16_t>(options.total_station_port));
  sensorlink::ImuServer imu(options.host, static_cast<std::uint16_t>(options.imu_port));
  if (listening) listening(server.port(), station.port(), imu.port());
  const double te = sc.controller_period_s;
  const double timeout_real_s = options.command_timeout_s / options.time_scale;
  CycleClock clock(te, options.time_scale);
  const long steps = static_cast<long>(std::llround(sc.duration_s / te));
  // Serves the links until just before the tick's deadline, then sleeps to it. The margin
  // leaves the last poll's own time inside the tick (chosen: 0.3 ms).
  constexpr double kMarginS = 3e-4;
  auto serve_until_deadline = [&]() {
    do {
      server.poll(std::clamp(clock.remaining_real_s() - kMarginS, 0.0, 0.002));
      station.poll(0.0);
      imu.poll(0.0);
    } while (clock.remaining_real_s() > kMarginS && !stop.load(std::memory_order_relaxed));
    if (!clock.wait()) ++stats.deadline_misses;
  };
  plc::PlantData data;
  data.status = plc::PlantStatus::Running;
  bool held_before = false, deployed = false;
  connect::Phase phase = connect::Phase::Parked;
  // The sensors and the operator at t, published for the controller's next cycle.
  auto publish_sensed = [&](double t) {
    const sim::PlantOutput sensed = plant.sense(t);
    if (sensed.total_station) station.set_measurement({*sensed.total_station, t});
    if (sensed.imu) (void)imu.push({*sensed.imu, t});
    if (sensed.command != connect::Command::None) server.press(button_of(sensed.command));
    data.plant_time_s = t;
    data.encoder_rad = sensed.encoders_rad;
    data.inclinometer_rad = sensed.inclinometer_rad;
  };
  // The scenario's clock starts with the controller's first command: until then the plant
  // serves its state at t = 0 (the heartbeat running, the valves closed by the watchdog) and
  // nothing moves, the sea neither. A run over the links then meets the sea as the in-process
  // run does, however long the controller takes to start (its predictor's training).
  bool started = false;
  publish_sensed(0.0);
  for (long k = 0; k < steps && !stop.load(std::memory_order_relaxed);) {
    const double t = static_cast<double>(k) * te;
    ++data.heartbeat;
    server.publish(data);
    serve_until_deadline();
    // The period from t: the controller's last command, or the watchdog's hold.
    bool held = false;
    sim::ControllerCycle cycle = command_or_hold(server, plc::monotonic_s(), timeout_real_s,
                                                 plant.true_angles_rad(), phase, &held);
    if (held) {
      ++stats.valves_closed_ticks;
      if (!held_before) {
        ++stats.watchdog_trips;
        if (const auto last = server.last_command()) {
          stats.watchdog_reaction_max_s =
              std::max(stats.watchdog_reaction_max_s,
                       (plc::monotonic_s() - last->second) * options.time_scale);
        }
      }
    }
    held_before = held;
    data.status = plc::PlantStatus::Running | (held ? plc::PlantStatus::ValvesClosedByWatchdog : 0) |
                  ((server.coils() & plc::Button::EmergencyStop) ? plc::PlantStatus::EmergencyStopCircuit
                                                                 : 0) |
                  (cycle.status.procedure.clamp_closed ? plc::PlantStatus::ClampClosed : 0);
    started = started || server.last_command().has_value();
    if (!started) continue;
    phase = cycle.status.procedure.phase;
    deployed = deployed || phase != connect::Phase::Parked;
    cycle.status.deployed = deployed;
    plant.apply(t, cycle);
    ++stats.ticks;
    if (plant.finished()) {
      stats.finished = true;
      break;
    }
    ++k;
    if (k < steps) publish_sensed(static_cast<double>(k) * te);
  }
  // The end of the scenario: the status bit, served (the heartbeat going on) for linger_s.
  data.status |= plc::PlantStatus::EndOfScenario;
  const long linger_ticks = static_cast<long>(std::ceil(options.linger_s * options.time_scale / te));
  for (long i = 0; i < linger_ticks && !stop.load(std::memory_order_relaxed); ++i) {
    ++data.heartbeat;
    server.publish(data);
    serve_until_deadline();
  }
  return plant.finish();
}

}  // namespace mla::deploy
