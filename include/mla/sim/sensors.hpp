// The connection's sensors and the faults injected into them (thesis Fig. 5.21): the total
// station measures the manifold pose 0_P_m (two prisms, noise of 1 mm + 1.5 ppm of the range),
// the IMU the FLNG attitude, each at its rate and with its latency, each watched by a
// connect::SensorWatchdog. Faults start at a time or a given time after the procedure enters a
// phase; every fault of a scenario acts on its own (two emergency stops stop twice). Noise from
// core::Random: the same on every platform for a seed.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mla/connect/procedure.hpp"
#include "mla/core/random.hpp"
#include "mla/sim/pose_prediction.hpp"

namespace mla::sim {

class ManifoldMotion;

struct SensorSpec {
  double rate_hz = 10.0;       // samples per second
  double latency_s = 0.1;      // age of a sample when it arrives [s]
  double noise_m = 0.001;      // total station: 1 mm + 1.5 ppm of the range (1 sigma)
  double noise_ppm = 1.5;
  double noise_rad = 0.0;      // IMU attitude noise (1 sigma) [rad]
  double timeout_s = 0.5;      // watchdog: stale after this long without a good sample [s]
  double outlier_m = 0.3;      // watchdog: a jump beyond this is an outlier [m] (IMU: [rad])
};

// The total station's noise on each DoF of the manifold pose at `range_m` [m] from it (1 sigma;
// m on the positions and, its prisms about 1 m apart, rad on the angles): noise_m + noise_ppm of
// the range.
[[nodiscard]] inline double total_station_sigma(const SensorSpec& spec, double range_m) noexcept {
  return spec.noise_m + 1e-6 * spec.noise_ppm * range_m;
}

// ValveStuck: a hydraulic joint's spool valve stuck closed (its command held at zero), the
// joint stops while its reference goes on: the following-error monitor must stop the arm.
enum class FaultKind { TotalStationDropout, TotalStationOutlier, ImuFrozen, EmergencyStop, ValveStuck };
[[nodiscard]] const char* to_string(FaultKind kind) noexcept;  // "total_station_dropout", ...

// One injected fault. Trigger: a time (`at_s` >= 0), or `after_s` seconds after the procedure
// first enters `phase` (a connect::Phase name; `at_s` < 0) -- exactly one of the two.
struct Fault {
  FaultKind kind = FaultKind::TotalStationDropout;
  double at_s = -1.0;     // start time [s]; < 0: triggered by `phase`
  std::string phase;      // e.g. "approach"
  double after_s = 0.0;   // delay after entering `phase` [s]
  // How long a dropout, a frozen IMU or an outlier lasts [s] (> 0; +inf: to the end of the
  // run). An emergency stop is an instant: its duration must stay +inf.
  double duration_s = std::numeric_limits<double>::infinity();
  double magnitude_m = 1.0;  // outlier: offset of the measured manifold along y_0 [m]
  int joint = 0;             // valve_stuck: 0 phi, 1 alpha, 2 beta
  // Throws std::invalid_argument naming `where` (e.g. "faults[2]"), the field and the value.
  void validate(const std::string& where) const;
};

// When the faults of a scenario act. Call update() once per controller cycle with the phase
// of the procedure; a phase trigger resolves to a start time the first time its phase has
// lasted `after_s`. Each fault fires once; its window is [start, start + duration).
class FaultSchedule {
 public:
  explicit FaultSchedule(std::vector<Fault> faults);
  // Resolves the phase triggers at time t [s] (`phase` entered at `phase_since_s`) and lists
  // the faults that start in this cycle (started()).
  void update(double t_s, connect::Phase phase, double phase_since_s);
  // Whether a fault of `kind` acts at t; `magnitude` receives its magnitude_m.
  [[nodiscard]] bool active(FaultKind kind, double t_s, double* magnitude = nullptr) const noexcept;
  // Whether fault i acts at t (started and not yet over).
  [[nodiscard]] bool active(std::size_t i, double t_s) const noexcept;
  // Indices (into faults()) of the faults that started in the last update().
  [[nodiscard]] const std::vector<std::size_t>& started() const noexcept { return started_; }
  [[nodiscard]] const std::vector<Fault>& faults() const noexcept { return faults_; }
  // The resolved start time of fault i (+inf while its trigger has not come).
  [[nodiscard]] double start_s(std::size_t i) const noexcept { return start_s_[i]; }

 private:
  std::vector<Fault> faults_;
  std::vector<double> start_s_;
  std::vector<bool> fired_;
  std::vector<std::size_t> started_;
};

// The total station and the IMU themselves: their raw samples at their rates, with their
// latency and noise and the faults acting (a dropout gives no sample, an outlier an offset one,
// a frozen IMU no new one), unwatched.
class SensorSimulator {
 public:
  SensorSimulator(const SensorSpec& total_station, const SensorSpec& imu,
                  const ManifoldMotion& motion, std::uint64_t seed);
  // Samples every stream due at t [s] (called every controller cycle).
  void sample(double t_s, const FaultSchedule& faults);
  // This cycle's samples: the manifold pose in R_0 (x, y, z [m], roll, pitch, yaw [rad]) and
  // the FLNG attitude (roll, pitch, yaw [rad]); none when no sample arrived.
  [[nodiscard]] const std::optional<PoseVector>& total_station() const noexcept { return ts_; }
  [[nodiscard]] const std::optional<std::array<double, 3>>& imu() const noexcept { return imu_; }

 private:
  SensorSpec ts_spec_, imu_spec_;
  const ManifoldMotion& motion_;
  core::Random noise_;
  double ts_next_ = 0.0, imu_next_ = 0.0;
  std::optional<PoseVector> ts_;
  std::optional<std::array<double, 3>> imu_;
};

// What a controller makes of the samples: each stream watched by a connect::SensorWatchdog
// (stale, missing, outliers rejected) and its latest good sample.
class SensorEstimates {
 public:
  // `manifold_at_start`: the estimate until the first good total-station sample (the
  // manifold's nominal pose in R_0).
  SensorEstimates(const SensorSpec& total_station, const SensorSpec& imu,
                  const PoseVector& manifold_at_start);
  void observe(double t_s, const std::optional<PoseVector>& total_station,
               const std::optional<std::array<double, 3>>& imu) noexcept;
  // A good total-station sample arrived in the last observe() (total_station() holds it).
  [[nodiscard]] bool total_station_updated() const noexcept { return ts_updated_; }
  [[nodiscard]] const PoseVector& total_station() const noexcept { return ts_estimate_; }
  [[nodiscard]] const std::array<double, 3>& imu() const noexcept { return imu_estimate_; }
  [[nodiscard]] connect::SensorStatus total_station_status(double t_s) const noexcept {
    return ts_watch_.status(t_s);
  }
  [[nodiscard]] connect::SensorStatus imu_status(double t_s) const noexcept {
    return imu_watch_.status(t_s);
  }
  [[nodiscard]] long outliers_rejected() const noexcept {
    return ts_watch_.outliers() + imu_watch_.outliers();
  }

 private:
  connect::SensorWatchdog ts_watch_, imu_watch_;
  bool ts_updated_ = false;
  PoseVector ts_estimate_{};
  std::array<double, 3> imu_estimate_{};
};

// Both, in one loop: the sensors and their watchdogs.
class Sensors {
 public:
  Sensors(const SensorSpec& total_station, const SensorSpec& imu, const ManifoldMotion& motion,
          std::uint64_t seed);
  // Samples every stream due at t [s] (the controller calls it every cycle), with the faults
  // acting at t.
  void sense(double t_s, const FaultSchedule& faults) {
    simulator_.sample(t_s, faults);
    estimates_.observe(t_s, simulator_.total_station(), simulator_.imu());
  }
  [[nodiscard]] bool total_station_updated() const noexcept {
    return estimates_.total_station_updated();
  }
  // The latest good samples (SensorEstimates).
  [[nodiscard]] const PoseVector& total_station() const noexcept {
    return estimates_.total_station();
  }
  [[nodiscard]] const std::array<double, 3>& imu() const noexcept { return estimates_.imu(); }
  [[nodiscard]] connect::SensorStatus total_station_status(double t_s) const noexcept {
    return estimates_.total_station_status(t_s);
  }
  [[nodiscard]] connect::SensorStatus imu_status(double t_s) const noexcept {
    return estimates_.imu_status(t_s);
  }
  [[nodiscard]] long outliers_rejected() const noexcept { return estimates_.outliers_rejected(); }

 private:
  SensorSimulator simulator_;
  SensorEstimates estimates_;
};

}  // namespace mla::sim
