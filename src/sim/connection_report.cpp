#include "mla/sim/connection_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "mla/kin/arm_file.hpp"
#include "mla/viz/svg_plot.hpp"
#include "joint_tracking_json.hpp"

namespace mla::sim {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;
constexpr const char* kPhaseColors[connect::kPhaseCount] = {
    "#9e9e9e", "#64b5f6", "#1e88e5", "#8e24aa", "#f4511e",
    "#43a047", "#fdd835", "#80deea", "#e53935", "#b71c1c"};


std::string fmt(double v, int digits = 4) {
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// `v` with `decimals` digits after the point: lengths to 0.1 mm (the total station's noise is
// 1 mm), times to 0.01 s (the PLC cycle is 30 ms).
std::string fixed(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}
std::string mm(double metres) { return fixed(1e3 * metres, 1) + " mm"; }
std::string seconds(double s) { return fixed(s, 2); }


// Every k-th sample so that the figures stay light (about 3000 points per curve).
std::vector<double> decimate(const std::vector<double>& v, std::size_t k) {
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); i += k) out.push_back(v[i]);
  return out;
}

viz::Panel arm_view(const ConnectionResult& r, const kin::ArmModel& arm, bool side,
                    const std::vector<std::size_t>& moments) {
  viz::Panel p;
  p.title = side ? "side view (y0-z0)" : "top view (x0-y0)";
  p.x_label = side ? "y0 [m]" : "x0 [m]";
  p.y_label = side ? "z0 [m]" : "y0 [m]";
  p.equal_aspect = true;
  static const char* colors[] = {"#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd", "#d62728", "#8c564b"};
  int c = 0;
  for (std::size_t i : moments) {
    kin::JointReadings q = arm.parking;
    for (int j = 0; j < 4; ++j) q[kActuatedJoints[j]] = r.series.q[j][i];
    q.theta_rad = 0.0;
    const kin::ArmPoints pts = kin::arm_points(arm, q, {});
    viz::Series s;
    s.label = "t " + fixed(r.series.t[i], 1) + " s, " +
              connect::to_string(static_cast<connect::Phase>(r.series.phase[i]));
    s.color = colors[c % 6];
    s.markers = true;
    for (const auto& pt : pts.p_0) {
      s.x.push_back(side ? pt.y() : pt.x());
      s.y.push_back(side ? pt.z() : pt.y());
    }
    p.series.push_back(s);
    const auto& m = r.series.manifold_p0[i];
    p.series.push_back({"", {side ? m[1] : m[0]}, {side ? m[2] : m[1]}, colors[c % 6], false, true, 0.0});
    ++c;
  }
  p.series.push_back({"manifold (dots)", {}, {}, "#444444"});
  return p;
}

}  // namespace

std::string connection_metrics_json(const ConnectionResult& r) {
  const ConnectionMetrics& m = r.metrics;
  nlohmann::json j;
  j["scenario"] = r.scenario.name;
  j["arm"] = r.scenario.arm;
  j["seed"] = r.scenario.seed;
  j["connected"] = m.connected;
  add_joint_tracking(j, m.joints, m.joint_tracking_err_max_rad);
  j["following_error_stops"] = m.following_error_stops;
  // The clearance (null when the arm file has no collision geometry: "undefined" says so).
  const ClearanceStats& cs = m.clearance;
  if (cs.monitored && std::isfinite(cs.minimum_m)) {
    j["clearance_min_m"] = cs.minimum_m;
    j["clearance_min_at"] = {{"t_s", cs.t_s},
                             {"phase", connect::to_string(cs.phase)},
                             {"arm_part", to_string(cs.part)},
                             {"obstacle", cs.obstacle},
                             {"arm_point_0_m", {cs.arm_point_0_m.x(), cs.arm_point_0_m.y(), cs.arm_point_0_m.z()}},
                             {"obstacle_point_0_m", {cs.obstacle_point_0_m.x(), cs.obstacle_point_0_m.y(),
                                                     cs.obstacle_point_0_m.z()}}};
    j["coupler_no_go_depth_max_m"] = cs.coupler_no_go_depth_max_m;
  } else {
    j["clearance_min_m"] = nullptr;
    j["undefined"]["clearance_min_m"] = "the arm file has no collision geometry (collision:)";
  }
  // A metric that is not defined is null, and "undefined" says why.
  auto optional = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  j["coupler_error_at_clamp_m"] = optional(m.coupler_error_at_clamp_m);
  j["pursuit_error_max_m"] = optional(m.pursuit_error_max_m);
  for (const auto& [key, why] : m.undefined_reasons) j["undefined"][key] = why;
  if (!j.contains("undefined")) j["undefined"] = nlohmann::json::object();
  j["generator_failures"] = m.generator_failures;
  nlohmann::json alarms = nlohmann::json::object();
  for (int c = 0; c < connect::kAlarmCauseCount; ++c) {
    const AlarmStats& a = m.alarms[c];
    if (a.cycles == 0 && a.events == 0) continue;
    alarms[connect::to_string(static_cast<connect::AlarmCause>(c))] = {
        {"events", a.events},         {"cycles", a.cycles},
        {"worst", connect::to_string(a.worst)}, {"value", a.value},
        {"threshold", a.threshold}};
  }
  j["alarms"] = alarms;
  j["tolerance_m"] = m.tolerance_m;
  j["limit_violations"] = m.limit_violations;
  j["stops"] = m.stops;
  j["refused_commands"] = m.refused_commands;
  j["ik_failures"] = m.ik_failures;
  j["fallbacks"] = m.fallbacks;
  j["outliers_rejected"] = m.outliers_rejected;
  j["simulated_s"] = m.simulated_s;
  j["wall_s"] = m.wall_s;
  j["real_time_factor"] = m.wall_s > 0.0 ? m.simulated_s / m.wall_s : 0.0;
  j["final_phase"] = m.final_phase;
  nlohmann::json phases;
  for (int p = 0; p < connect::kPhaseCount; ++p) {
    const PhaseStats& s = m.phases[p];
    phases[connect::to_string(static_cast<connect::Phase>(p))] = {
        {"duration_s", s.duration_s}, {"error_max_m", s.error_max_m},
        {"error_rms_m", s.error_rms_m}, {"alarms", s.alarms},
        {"stops", s.stops},           {"fallbacks", s.fallbacks},
        {"clearance_min_m", std::isfinite(s.clearance_min_m) ? nlohmann::json(s.clearance_min_m)
                                                             : nlohmann::json(nullptr)}};
  }
  j["phases"] = phases;
  return j.dump(2);
}

std::string connection_report_html(const ConnectionResult& r) {
  const ConnectionSeries& s = r.series;
  const ConnectionMetrics& m = r.metrics;
  const kin::ArmModel arm = r.scenario.arm_model();
  const std::size_t k = std::max<std::size_t>(1, s.t.size() / 3000);
  const std::vector<double> t = decimate(s.t, k);
  std::vector<std::string> figures;
  // 1. Distances and tolerance.
  {
    viz::Figure f;
    viz::Panel p;
    p.title = "coupler-manifold distance and the target distance d_p";
    p.x_label = "t [s]";
    p.y_label = "distance [m]";
    p.series.push_back({"coupler to manifold", t, decimate(s.manifold_distance_m, k), "#1f77b4"});
    p.series.push_back({"target distance d_p", t, decimate(s.target_distance_m, k), "#2ca02c", true});
    p.ref_lines.push_back({false, m.tolerance_m, "tolerance", "#d62728"});
    f.panels.push_back(p);
    viz::Panel e;
    e.title = "coupler error ||X_c - X_t|| (true target at the current d_p)";
    e.x_label = "t [s]";
    e.y_label = "error [m]";
    e.series.push_back({"coupler error", t, decimate(s.coupler_error_m, k), "#d62728"});
    e.ref_lines.push_back({false, m.tolerance_m, "tolerance", "#d62728"});
    e.y_min = 0.0;
    e.y_max = 2.5 * m.tolerance_m;
    f.panels.push_back(e);
    f.panel_height_px = 250;
    f.id = "distances";
    figures.push_back(viz::render_svg(f, true));
  }
  // 2. Joints: references against targets.
  {
    viz::Figure f;
    f.columns = 2;
    f.panel_width_px = 560;
    for (int j = 0; j < 4; ++j) {
      viz::Panel p;
      p.title = std::string("joint ") + kActuatedJointNames[j];
      p.x_label = "t [s]";
      p.y_label = "angle [deg]";
      std::vector<double> target = decimate(s.q_target[j], k), ref = decimate(s.q_ref[j], k);
      for (auto& v : target) v *= kDeg;
      for (auto& v : ref) v *= kDeg;
      p.series.push_back({"target q_t", t, target, "#d62728", true});
      p.series.push_back({"reference q_ref", t, ref, "#1f77b4"});
      f.panels.push_back(p);
    }
    f.id = "joints";
    figures.push_back(viz::render_svg(f, true));
  }
  // 2b. Joint tracking: the true angles against the references.
  {
    viz::Figure f;
    viz::Panel p;
    p.title = std::string("joint tracking error q - q_ref (") + to_string(m.joints) +
              " joints; 0 while the arm follows the manifold passively)";
    p.x_label = "t [s]";
    p.y_label = "error [deg]";
    static const char* colors[] = {"#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd"};
    for (int j = 0; j < 4; ++j) {
      std::vector<double> e;
      for (std::size_t i = 0; i < s.t.size(); i += k) e.push_back((s.q[j][i] - s.q_ref[j][i]) * kDeg);
      p.series.push_back({kActuatedJointNames[j], t, e, colors[j]});
    }
    f.panels.push_back(p);
    f.panel_height_px = 250;
    f.id = "joint-tracking";
    figures.push_back(viz::render_svg(f, true));
  }
  // 2c. Clearance: its trend, and the arm at its closest approach with the two witness points.
  const ClearanceStats& cs = m.clearance;
  const bool clearance = cs.monitored && std::isfinite(cs.minimum_m);
  if (clearance) {
    viz::Figure f;
    viz::Panel p;
    p.title = "clearance between the arm and what it must not touch (the phase's pairs)";
    p.x_label = "t [s]";
    p.y_label = "clearance [m]";
    std::vector<double> tc, c;
    for (std::size_t i = 0; i < s.t.size(); i += k) {
      if (!std::isfinite(s.clearance_m[i])) continue;
      tc.push_back(s.t[i]);
      c.push_back(s.clearance_m[i]);
    }
    p.series.push_back({"clearance", tc, c, "#1f77b4"});
    p.series.push_back({"closest approach", {cs.t_s}, {cs.minimum_m}, "#d62728", false, true, 0.0});
    p.ref_lines.push_back({false, 0.0, "contact", "#d62728"});
    p.y_min = std::min(0.0, cs.minimum_m);
    f.panels.push_back(p);
    f.panel_height_px = 250;
    f.id = "clearance";
    figures.push_back(viz::render_svg(f, true));
    viz::Figure v;
    v.columns = 2;
    v.panel_width_px = 560;
    v.panel_height_px = 420;
    for (const bool side : {true, false}) {
      viz::Panel a = arm_view(r, arm, side, {cs.sample});
      const Eigen::Vector3d& pa = cs.arm_point_0_m;
      const Eigen::Vector3d& po = cs.obstacle_point_0_m;
      a.series.push_back({"closest points (arm, " + cs.obstacle + ")",
                          {side ? pa.y() : pa.x(), side ? po.y() : po.x()},
                          {side ? pa.z() : pa.y(), side ? po.z() : po.y()}, "#d62728", false, true});
      v.panels.push_back(a);
    }
    v.id = "closest-approach";
    figures.push_back(viz::render_svg(v, true));
  }
  // 3. Arm and manifold at key moments: the first sample of each phase entered.
  std::vector<std::size_t> moments;
  for (std::size_t i = 0; i < s.phase.size(); ++i) {
    if ((i == 0 || s.phase[i] != s.phase[i - 1]) && moments.size() < 6) moments.push_back(i);
  }
  {
    viz::Figure f;
    f.columns = 2;
    f.panel_width_px = 560;
    f.panel_height_px = 420;
    f.panels.push_back(arm_view(r, arm, true, moments));
    f.panels.push_back(arm_view(r, arm, false, moments));
    f.id = "arm-views";
    figures.push_back(viz::render_svg(f, true));
  }
  // The state timeline as coloured bands.
  std::ostringstream timeline;
  const double total = s.t.empty() ? 1.0 : s.t.back();
  timeline << "<div class=\"timeline\">";
  for (std::size_t i = 0; i < s.phase.size();) {
    std::size_t j = i;
    while (j < s.phase.size() && s.phase[j] == s.phase[i]) ++j;
    const double t0 = i == 0 ? 0.0 : s.t[i - 1], t1 = s.t[j - 1];
    const char* name = connect::to_string(static_cast<connect::Phase>(s.phase[i]));
    timeline << "<div class=\"band\" style=\"width:" << fmt(100.0 * (t1 - t0) / total, 6)
             << "%;background:" << kPhaseColors[s.phase[i]] << "\" title=\"" << name << ": "
             << seconds(t0) << "-" << seconds(t1) << " s\">" << name << "</div>";
    i = j;
  }
  timeline << "</div>";

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
    << "<title>OpenMLA connection report: " << viz::escape_xml(r.scenario.name) << "</title>\n<style>"
    << "body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;margin:24px;color:#222;max-width:1180px}"
    << "h1{font-size:22px}h2{font-size:17px;margin-top:28px;border-bottom:1px solid #ddd}"
    << "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}"
    << "th{background:#f2f2f2}td.l,th.l{text-align:left}.ok{color:#2e7d32;font-weight:bold}.bad{color:#c62828;font-weight:bold}"
    << ".timeline{display:flex;width:100%;height:30px;font-size:11px;overflow:hidden;border:1px solid #aaa}"
    << ".band{color:#fff;overflow:hidden;white-space:nowrap;padding:7px 2px;box-sizing:border-box}"
    << "figure{margin:12px 0}svg{max-width:100%;height:auto}</style></head>\n<body>\n";
  h << "<h1>Connection report: " << viz::escape_xml(r.scenario.name) << "</h1>\n<p>" << viz::escape_xml(r.scenario.description)
    << "<br>arm <b>" << viz::escape_xml(r.scenario.arm) << "</b>, seed " << r.scenario.seed << ", planner "
    << to_string(r.scenario.planner_kind) << ", horizon reference " << to_string(r.scenario.reference)
    << ", " << to_string(m.joints) << " joints"
    << ", simulated " << fixed(m.simulated_s, 1) << " s in " << fixed(m.wall_s, 2) << " s ("
    << fmt(m.wall_s > 0 ? m.simulated_s / m.wall_s : 0.0, 3) << " x real time).</p>\n";
  h << "<p>Result: <span class=\"" << (m.connected ? "ok\">connected" : "bad\">not connected")
    << "</span>; coupler-manifold distance at the clamp "
    << (m.coupler_error_at_clamp_m ? mm(*m.coupler_error_at_clamp_m) : std::string("-"))
    << " (tolerance " << mm(m.tolerance_m) << "); largest pursuit error "
    << (m.pursuit_error_max_m ? mm(*m.pursuit_error_max_m) : std::string("- (no pursuit)")) << "; "
    << m.stops << " stop(s), "
    << m.limit_violations << " limit violation(s), final phase " << viz::escape_xml(m.final_phase) << ".</p>\n";
  h << "<h2>State timeline</h2>\n" << timeline.str() << "\n";
  h << "<h2>Coupler and manifold</h2>\n<figure>" << figures[0] << "</figure>\n";
  h << "<h2>Joints: references and targets</h2>\n<figure>" << figures[1] << "</figure>\n";
  double tracking_max = 0.0;
  for (double e : m.joint_tracking_err_max_rad) tracking_max = std::max(tracking_max, e * kDeg);
  h << "<h2>Joint tracking</h2>\n<p>Largest |q - q_ref| " << fmt(tracking_max, 3) << " deg";
  if (m.following_error_stops > 0) h << "; " << m.following_error_stops << " following-error stop(s)";
  h << ".</p>\n<figure>" << figures[2] << "</figure>\n";
  std::size_t next = 3;
  if (clearance) {
    h << "<h2>Clearance</h2>\n<p>Smallest clearance " << mm(cs.minimum_m) << " at t = "
      << fixed(cs.t_s, 2) << " s (" << connect::to_string(cs.phase) << "), between the "
      << to_string(cs.part) << " and the " << viz::escape_xml(cs.obstacle)
      << "; the coupler went at most " << mm(cs.coupler_no_go_depth_max_m)
      << " into the no-go volume before the approach.</p>\n<figure>" << figures[next]
      << "</figure>\n<figure id=\"closest-approach\">" << figures[next + 1] << "</figure>\n";
    next += 2;
  } else {
    h << "<h2>Clearance</h2>\n<p>Not monitored: the arm file has no collision geometry.</p>\n";
  }
  h << "<h2>Arm and manifold at key moments</h2>\n<figure id=\"arm-views\">" << figures[next]
    << "</figure>\n";
  h << "<h2>Phases</h2>\n<table><tr><th class=\"l\">phase</th><th>duration [s]</th><th>error max [mm]</th>"
    << "<th>error RMS [mm]</th><th>alarm cycles</th><th>stops</th><th>fallbacks</th></tr>\n";
  for (int p = 0; p < connect::kPhaseCount; ++p) {
    const PhaseStats& ps = m.phases[p];
    if (ps.samples == 0) continue;
    h << "<tr><td class=\"l\">" << connect::to_string(static_cast<connect::Phase>(p)) << "</td><td>"
      << seconds(ps.duration_s) << "</td><td>" << fixed(1e3 * ps.error_max_m, 1) << "</td><td>"
      << fixed(1e3 * ps.error_rms_m, 1) << "</td><td>" << ps.alarms << "</td><td>" << ps.stops
      << "</td><td>" << ps.fallbacks << "</td></tr>\n";
  }
  // The alarms raised, in order. An alarm event names its level; when the events carry the
  // alarm's cause, value and threshold they are in its text, shown here as they are.
  h << "</table>\n<h2>Alarms</h2>\n";
  std::size_t alarm_count = 0;
  std::ostringstream alarms;
  for (const ConnectionEvent& e : r.events) {
    if (e.what.rfind("alarm", 0) != 0) continue;
    alarms << "<tr><td>" << seconds(e.t_s) << "</td><td class=\"l\">" << viz::escape_xml(e.what)
           << "</td></tr>\n";
    ++alarm_count;
  }
  if (alarm_count == 0) {
    h << "<p>No alarm.</p>\n";
  } else {
    h << "<table id=\"alarms\"><tr><th>t [s]</th><th class=\"l\">alarm</th></tr>\n" << alarms.str()
      << "</table>\n";
  }
  h << "<h2>Events</h2>\n<table><tr><th>t [s]</th><th class=\"l\">event</th></tr>\n";
  for (const ConnectionEvent& e : r.events) {
    h << "<tr><td>" << seconds(e.t_s) << "</td><td class=\"l\">" << viz::escape_xml(e.what) << "</td></tr>\n";
  }
  h << "</table>\n<h2>Metrics (metrics.json)</h2>\n<pre>" << viz::escape_xml(connection_metrics_json(r))
    << "</pre>\n";
  // A small script marks the page as rendered and records where each figure is on the page
  // (CSS pixels: left top width height), for the headless-browser tests.
  h << "<script>document.body.dataset.figures=String(document.querySelectorAll('figure svg').length);"
    << "for(const s of document.querySelectorAll('figure svg')){const b=s.getBoundingClientRect();"
    << "s.dataset.pageRect=[b.left+window.scrollX,b.top+window.scrollY,b.width,b.height].join(' ');}"
    << "document.body.dataset.ready='1';</script>\n</body></html>\n";
  return h.str();
}

std::vector<std::filesystem::path> write_connection_outputs(const ConnectionResult& r,
                                                            const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> written;
  {
    const auto path = dir / "metrics.json";
    auto out = open_output_file(path);
    out << connection_metrics_json(r) << '\n';
    written.push_back(path);
  }
  {
    const auto path = dir / "timeseries.csv";
    auto out = open_output_file(path);
    out << "t,phase,alarm,target_distance_m,coupler_error_m,manifold_distance_m";
    for (const char* n : kActuatedJointNames) {
      out << ',' << n << "_target_rad," << n << "_ref_rad," << n << "_rad";
    }
    out << ",coupler_x_m,coupler_y_m,coupler_z_m,manifold_x_m,manifold_y_m,manifold_z_m,clearance_m"
           ",manifold_roll_rad,manifold_pitch_rad,manifold_yaw_rad,flng_roll_rad,flng_pitch_rad,"
           "flng_yaw_rad,alarm_cause,total_station_status,imu_status,encoders_status,"
           "clearance_estimate_m,clearance_stop_distance_m,clearance_closing_m\n";
    out.precision(10);
    const ConnectionSeries& s = r.series;
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      out << s.t[i] << ',' << connect::to_string(static_cast<connect::Phase>(s.phase[i])) << ','
          << connect::to_string(static_cast<connect::Alarm>(s.alarm[i])) << ','
          << s.target_distance_m[i] << ',' << s.coupler_error_m[i] << ',' << s.manifold_distance_m[i];
      for (int j = 0; j < 4; ++j) out << ',' << s.q_target[j][i] << ',' << s.q_ref[j][i] << ',' << s.q[j][i];
      for (double v : s.coupler_p0[i]) out << ',' << v;
      for (double v : s.manifold_p0[i]) out << ',' << v;
      out << ',' << s.clearance_m[i];
      for (double v : s.manifold_rpy[i]) out << ',' << v;
      for (double v : s.flng_rpy[i]) out << ',' << v;
      out << ','
          << (s.alarm_cause[i] < 0 ? "none"
                                   : connect::to_string(static_cast<connect::AlarmCause>(s.alarm_cause[i])));
      for (const auto& status : s.sensor_status) {
        out << ',' << (status[i] < 0 ? "unknown"
                                     : connect::to_string(static_cast<connect::SensorStatus>(status[i])));
      }
      out << ',' << s.clearance_estimate_m[i] << ',' << s.clearance_stop_distance_m[i] << ','
          << s.clearance_closing_m[i] << '\n';
    }
    written.push_back(path);
  }
  {
    const auto path = dir / "events.csv";
    auto out = open_output_file(path);
    out << "t,event\n";
    for (const ConnectionEvent& e : r.events) out << e.t_s << ",\"" << e.what << "\"\n";
    written.push_back(path);
  }
  {
    const auto path = dir / "report.html";
    auto out = open_output_file(path);
    out << connection_report_html(r);
    written.push_back(path);
  }
  return written;
}

}  // namespace mla::sim
