#include "mla/joint/experiments.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "mla/core/yaml_reader.hpp"
#include "mla/ident/frf.hpp"
#include "mla/ident/step.hpp"

namespace mla::joint {

namespace {

// The arm's hydraulics with the encoders noise-free (the sweep records the true velocity).
kin::ArmHydraulics noise_free(kin::ArmHydraulics h) {
  for (auto& j : h.joints) {
    j.encoder_noise_rad = 0.0;
    j.encoder_resolution_rad = 0.0;
  }
  return h;
}

void check_joint(int joint) {
  if (joint < 0 || joint >= kJoints) {
    throw std::invalid_argument("joint index " + std::to_string(joint) + " out of range [0, 2]");
  }
}

}  // namespace

int joint_index(const std::string& name) {
  for (int j = 0; j < kJoints; ++j) {
    if (name == kJointNames[j]) return j;
  }
  throw std::invalid_argument("unknown joint '" + name + "' (expected phi, alpha or beta)");
}

ident::GainCurve identify_gain_curve(const kin::ArmHydraulics& hydraulics, int joint,
                                     const std::string& source) {
  check_joint(joint);
  Plant plant(noise_free(hydraulics), 1, source);
  const ident::SweepDesign design;  // the thesis' sweep
  const ident::SweepCommand cmd = ident::sweep_command(design);
  const double dt = 1.0 / design.fs_hz;
  std::vector<double> w(cmd.u.size());
  JointArray u{};
  const JointArray no_load{};
  for (std::size_t i = 0; i < cmd.u.size(); ++i) {
    u[static_cast<std::size_t>(joint)] = cmd.u[i];
    if (!plant.step(u, no_load, dt)) throw std::logic_error("sweep period off the plant step");
    w[i] = plant.state(joint).v_rad_s;
  }
  try {
    return ident::analyze_gain_curve(cmd.t_s, cmd.u, w, ident::GainCurveOptions{});
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": hydraulics.joints." + kJointNames[joint] +
                                ": the gain curve's identification failed: " + e.what());
  }
}

StepTestResult step_test(const kin::ArmHydraulics& hydraulics, int joint,
                         const std::string& source, double step_u, double duration_s) {
  check_joint(joint);
  if (!(std::abs(step_u) > 0.0 && std::abs(step_u) <= 1.0)) {
    throw std::invalid_argument("step: u " + core::format_number(step_u) +
                                " must be in [-1, 1] and non-zero");
  }
  if (!(duration_s > 1.0 && duration_s <= 600.0)) {
    throw std::invalid_argument("step: duration " + core::format_number(duration_s) +
                                " s must be in (1, 600]");
  }
  Plant plant(noise_free(hydraulics), 1, source);
  StepTestResult r;
  const auto n = static_cast<std::size_t>(std::lround(duration_s / kPlantStepS));
  r.t_s.reserve(n);
  r.u.reserve(n);
  r.velocity_rad_s.reserve(n);
  JointArray u{};
  const JointArray no_load{};
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kPlantStepS;
    // Sample i: the velocity at t and the command applied over [t, t + 1 ms).
    u[static_cast<std::size_t>(joint)] = t >= 1.0 - 0.5 * kPlantStepS ? step_u : 0.0;
    r.t_s.push_back(t);
    r.u.push_back(u[static_cast<std::size_t>(joint)]);
    r.velocity_rad_s.push_back(plant.state(joint).v_rad_s);
    if (!plant.step(u, no_load, kPlantStepS)) throw std::logic_error("step off the plant step");
  }
  const ident::StepMetrics m =
      ident::step_metrics(r.t_s, r.u, r.velocity_rad_s, ident::StepOptions{});
  r.delay_s = m.delay_s;
  r.rise_time_s = m.rise_time_s;
  r.overshoot_pct = m.overshoot_pct;
  r.steady_velocity_rad_s = m.output_final;
  return r;
}

void BodeOptions::validate() const {
  const auto bad = [](const char* field, double v, const char* want) {
    throw std::invalid_argument(std::string("bode ") + field + ": " + core::format_number(v) +
                                " " + want);
  };
  if (!(amplitude_rad_s > 0.0) || !std::isfinite(amplitude_rad_s)) bad("amplitude", amplitude_rad_s, "must be > 0");
  if (!(fs_hz > 0.0) || !std::isfinite(fs_hz) || fs_hz > 1.0 / kPlantStepS) bad("fs_hz", fs_hz, "must be in (0, 1000]");
  if (std::abs(1.0 / fs_hz / kPlantStepS - std::round(1.0 / fs_hz / kPlantStepS)) > 1e-9)
    bad("fs_hz", fs_hz, "must give a whole number of plant steps (1 ms) per sample");
  if (!(f_min_hz > 0.0) || !std::isfinite(f_min_hz)) bad("f_min_hz", f_min_hz, "must be > 0");
  if (!(f_max_hz > f_min_hz) || !(f_max_hz <= fs_hz / 8.0)) bad("f_max_hz", f_max_hz, "must be in (f_min, fs / 8]");
  if (frequencies < 2 || frequencies > 1000) bad("frequencies", frequencies, "must be in [2, 1000]");
  if (settle_periods < 0 || settle_periods > 100) bad("settle_periods", settle_periods, "must be in [0, 100]");
  if (measure_periods < 4 || measure_periods > 100 || measure_periods % 2 != 0)
    bad("measure_periods", measure_periods, "must be even, in [4, 100]");
}

BodeResult bode_test(const kin::ArmHydraulics& hydraulics, int joint, const std::string& source,
                     const BodeOptions& o) {
  check_joint(joint);
  o.validate();
  const ident::GainCurve curve = identify_gain_curve(hydraulics, joint, source);
  Plant plant(hydraulics, o.seed, source);
  const double dt = 1.0 / o.fs_hz;
  BodeResult result;
  const JointArray no_load{};
  double last_f = 0.0;
  for (int k = 0; k < o.frequencies; ++k) {
    const double target =
        o.f_min_hz * std::pow(o.f_max_hz / o.f_min_hz, k / static_cast<double>(o.frequencies - 1));
    const auto per_period = static_cast<std::size_t>(std::lround(o.fs_hz / target));
    const double f = o.fs_hz / static_cast<double>(per_period);
    if (f == last_f) continue;  // two targets snapped to the same frequency
    last_f = f;
    plant.reset({0.0, 0.0, 0.0});
    const std::size_t settle = per_period * static_cast<std::size_t>(o.settle_periods);
    const std::size_t measured = per_period * static_cast<std::size_t>(o.measure_periods);
    std::vector<double> x, y;
    x.reserve(measured);
    y.reserve(measured);
    std::vector<double> q(settle + measured + 2);
    std::vector<double> w_in(settle + measured + 2);
    JointArray u{};
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double t = static_cast<double>(i) * dt;
      w_in[i] = o.amplitude_rad_s * std::sin(2.0 * std::numbers::pi * f * t);
      q[i] = plant.read_encoders()[static_cast<std::size_t>(joint)];
      u[static_cast<std::size_t>(joint)] = curve.inverse.command(w_in[i]);
      if (!plant.step(u, no_load, dt)) throw std::logic_error("bode period off the plant step");
    }
    // The velocity at sample i by central differences of the encoder.
    for (std::size_t i = settle + 1; i <= settle + measured; ++i) {
      x.push_back(w_in[i]);
      y.push_back((q[i + 1] - q[i - 1]) / (2.0 * dt));
    }
    ident::FrfOptions fo;
    fo.nfft = 2 * per_period;
    fo.overlap = 0.5;
    const ident::Frf frf = ident::estimate_frf(x, y, o.fs_hz, fo);
    // The excitation's bin: two periods per segment.
    const std::size_t bin = 1;  // k = 2 (the FRF starts at k = 1)
    const std::complex<double> h = frf.h[bin];
    // The central difference's gain sin(w dt) / (w dt), taken out.
    const double wdt = 2.0 * std::numbers::pi * f * dt;
    result.points.push_back(BodePoint{f, 20.0 * std::log10(std::abs(h) * wdt / std::sin(wdt)),
                                      std::arg(h) * 180.0 / std::numbers::pi,
                                      frf.coherence[bin]});
  }
  result.low_frequency_gain_db = result.points.front().gain_db;
  const double level = result.low_frequency_gain_db - 3.0;
  for (std::size_t i = 1; i < result.points.size(); ++i) {
    const BodePoint& a = result.points[i - 1];
    const BodePoint& b = result.points[i];
    if (b.gain_db < level) {
      const double s = (level - a.gain_db) / (b.gain_db - a.gain_db);
      result.bandwidth_hz = std::exp(std::log(a.frequency_hz) +
                                     s * (std::log(b.frequency_hz) - std::log(a.frequency_hz)));
      break;
    }
  }
  return result;
}

}  // namespace mla::joint
