// The PLC/arm simulator (`mla plant serve`): the simulated plant of a scenario
// (sim::ConnectionPlant: sea, vessels, joints, sensors, faults and the operator's script) behind
// the same interfaces as a real installation: the PLC's Modbus TCP server (mla::plc: encoders,
// status, the deck's buttons, the valve commands), the total station's GeoCOM-style server and
// the IMU's $PASHR stream (mla::sensorlink). It ticks at the controller period on an
// absolute-deadline clock, K times faster than real time with a time scale K. The scenario's
// clock (the sea, the operator's script) starts with the controller's first command. The PLC's
// watchdog: no command written for `command_timeout_s` of plant time closes the valves (the
// joints hold). It raises the end-of-scenario status bit when the operator's script is over
// (or at the scenario's duration), serves on for `linger_s` of real time so that the
// controller sees it, and returns.
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "mla/plc/registers.hpp"
#include "mla/sim/connection.hpp"

namespace mla::deploy {

struct PlantServerOptions {
  std::string host = "127.0.0.1";
  int modbus_port = 1502, total_station_port = 1503, imu_port = 1504;  // 0: a free port
  plc::RegisterMap register_map;
  double time_scale = 1.0;
  double command_timeout_s = 0.1;  // plant time
  double linger_s = 1.0;           // real time
};

struct PlantServerStats {
  long ticks = 0;
  long watchdog_trips = 0;        // rises of the valves-closed state
  long valves_closed_ticks = 0;   // ticks with the valves closed by the watchdog
  long deadline_misses = 0;
  // The largest age of the controller's last command when the watchdog closed the valves,
  // in plant time [s] (the watchdog's reaction: its timeout plus at most a tick); 0 without a
  // trip after a command.
  double watchdog_reaction_max_s = 0.0;
  bool finished = false;          // the operator's script ended (not stopped by a signal)
};

// The ports actually listened on (after a port 0).
using ListeningCallback = std::function<void(int modbus, int total_station, int imu)>;

// Serves until the scenario ends or `stop` (a signal); returns the true poses' record (the
// coupler against the manifold: coupler_error_at_clamp_m is the true distance at the clamp).
[[nodiscard]] sim::ConnectionResult serve_plant(const sim::ConnectionScenario& scenario,
                                                const PlantServerOptions& options,
                                                const std::atomic<bool>& stop,
                                                PlantServerStats& stats,
                                                const ListeningCallback& listening = {});

}  // namespace mla::deploy
