#include "mla/sim/sensors.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "mla/sim/manifold_motion.hpp"

namespace mla::sim {

const char* to_string(FaultKind kind) noexcept {
  switch (kind) {
    case FaultKind::TotalStationDropout: return "total_station_dropout";
    case FaultKind::TotalStationOutlier: return "total_station_outlier";
    case FaultKind::ImuFrozen: return "imu_frozen";
    case FaultKind::ValveStuck: return "valve_stuck";
    case FaultKind::EmergencyStop: return "emergency_stop";
  }
  return "?";
}

void Fault::validate(const std::string& where) const {
  auto fail = [&](const std::string& field, double value, const std::string& what) {
    std::ostringstream msg;
    msg << where << " (" << to_string(kind) << "): " << field << " = " << value << ": " << what;
    throw std::invalid_argument(msg.str());
  };
  const bool by_time = at_s >= 0.0;
  if (std::isnan(at_s) || std::isinf(at_s)) fail("at_s", at_s, "must be a finite time");
  if (by_time && !phase.empty()) {
    throw std::invalid_argument(where + ": at_s and phase '" + phase +
                                "' both given: a fault has one trigger");
  }
  if (!by_time) {
    if (phase.empty()) {
      throw std::invalid_argument(where + ": no trigger: give at_s, or phase (and after_s)");
    }
    connect::Phase p{};
    if (!connect::phase_from_string(phase.c_str(), p)) {
      std::string known;
      for (int i = 0; i < connect::kPhaseCount; ++i) {
        known += std::string(i ? ", " : "") + connect::to_string(static_cast<connect::Phase>(i));
      }
      throw std::invalid_argument(where + ": phase '" + phase + "' is not a phase (" + known + ")");
    }
  }
  if (!(after_s >= 0.0) || !std::isfinite(after_s)) fail("after_s", after_s, "must be >= 0");
  if (by_time && after_s != 0.0) fail("after_s", after_s, "applies only with a phase trigger");
  if (kind == FaultKind::EmergencyStop) {
    if (!std::isinf(duration_s)) fail("duration_s", duration_s, "does not apply to an emergency stop");
  } else if (!(duration_s > 0.0)) {
    fail("duration_s", duration_s, "must be > 0 (omit it for a fault to the end of the run)");
  }
  if (kind == FaultKind::ValveStuck && (joint < 0 || joint > 2)) {
    fail("joint", joint, "must be 0 (phi), 1 (alpha) or 2 (beta)");
  }
  if (kind == FaultKind::TotalStationOutlier && !(std::isfinite(magnitude_m) && magnitude_m != 0.0)) {
    fail("magnitude_m", magnitude_m, "must be finite and non-zero");
  }
}

FaultSchedule::FaultSchedule(std::vector<Fault> faults)
    : faults_(std::move(faults)),
      start_s_(faults_.size(), std::numeric_limits<double>::infinity()),
      fired_(faults_.size(), false) {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (faults_[i].at_s >= 0.0) start_s_[i] = faults_[i].at_s;
  }
  started_.reserve(faults_.size());
}

void FaultSchedule::update(double t, connect::Phase phase, double phase_since_s) {
  started_.clear();
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (fired_[i]) continue;
    const Fault& f = faults_[i];
    if (f.at_s < 0.0 && std::isinf(start_s_[i]) && f.phase == connect::to_string(phase) &&
        t - phase_since_s >= f.after_s) {
      start_s_[i] = t;
    }
    if (t >= start_s_[i]) {
      fired_[i] = true;
      started_.push_back(i);
    }
  }
}

bool FaultSchedule::active(std::size_t i, double t) const noexcept {
  // start + inf = inf: a fault to the end of the run.
  return fired_[i] && t >= start_s_[i] && t < start_s_[i] + faults_[i].duration_s;
}

bool FaultSchedule::active(FaultKind kind, double t, double* magnitude) const noexcept {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (faults_[i].kind != kind || !active(i, t)) continue;
    if (magnitude) *magnitude = faults_[i].magnitude_m;
    return true;
  }
  return false;
}

SensorSimulator::SensorSimulator(const SensorSpec& total_station, const SensorSpec& imu,
                                 const ManifoldMotion& motion, std::uint64_t seed)
    : ts_spec_(total_station), imu_spec_(imu), motion_(motion), noise_(seed ^ 0x5eed5eedULL) {}

void SensorSimulator::sample(double t, const FaultSchedule& faults) {
  ts_.reset();
  imu_.reset();
  if (t >= ts_next_ - 1e-9) {
    ts_next_ += 1.0 / ts_spec_.rate_hz;
    if (!faults.active(FaultKind::TotalStationDropout, t)) {
      PoseVector v = pose_vector(motion_.at(std::max(0.0, t - ts_spec_.latency_s)).X_0m);
      const double range = Eigen::Vector3d(v[0], v[1], v[2]).norm();
      const double sigma = total_station_sigma(ts_spec_, range);
      for (int i = 0; i < 3; ++i) v[i] += noise_.normal(0.0, sigma);
      for (int i = 3; i < 6; ++i) v[i] += noise_.normal(0.0, sigma);  // prisms ~1 m apart
      double outlier = 0.0;
      if (faults.active(FaultKind::TotalStationOutlier, t, &outlier)) v[1] += outlier;
      ts_ = v;
    }
  }
  if (t >= imu_next_ - 1e-9) {
    imu_next_ += 1.0 / imu_spec_.rate_hz;
    const kin::FlngAttitude a = motion_.at(std::max(0.0, t - imu_spec_.latency_s)).attitude;
    const std::array<double, 3> v{a.roll_rad + noise_.normal(0.0, imu_spec_.noise_rad),
                                  a.pitch_rad + noise_.normal(0.0, imu_spec_.noise_rad),
                                  a.yaw_rad + noise_.normal(0.0, imu_spec_.noise_rad)};
    // A frozen IMU repeats its last value: no new measurement reaches the watchdog, which
    // declares the stream stale after its timeout.
    if (!faults.active(FaultKind::ImuFrozen, t)) imu_ = v;
  }
}

SensorEstimates::SensorEstimates(const SensorSpec& total_station, const SensorSpec& imu,
                                 const PoseVector& manifold_at_start)
    : ts_watch_(total_station.timeout_s, total_station.outlier_m),
      imu_watch_(imu.timeout_s, imu.outlier_m),
      ts_estimate_(manifold_at_start) {}

void SensorEstimates::observe(double t, const std::optional<PoseVector>& ts,
                              const std::optional<std::array<double, 3>>& imu) noexcept {
  ts_updated_ = false;
  if (ts && ts_watch_.measure(t, {(*ts)[0], (*ts)[1], (*ts)[2]}) == connect::SensorStatus::Ok) {
    ts_estimate_ = *ts;
    ts_updated_ = true;
  }
  if (imu && imu_watch_.measure(t, *imu) == connect::SensorStatus::Ok) imu_estimate_ = *imu;
}

Sensors::Sensors(const SensorSpec& total_station, const SensorSpec& imu,
                 const ManifoldMotion& motion, std::uint64_t seed)
    : simulator_(total_station, imu, motion, seed),
      estimates_(total_station, imu, pose_vector(motion.at(0.0).X_0m)) {}

}  // namespace mla::sim
