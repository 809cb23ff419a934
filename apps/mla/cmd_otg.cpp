// `mla otg`: the trajectory generator's jobs.
//   mla otg batch [--sync] [--phase] [--step S]   CSV problems on stdin -> CSV results on stdout
//                            (a contract; optional qmin,qmax columns: position ranges)
//   mla otg plot --out DIR   the showcase figures (thesis Fig. 4.3 example, 7-axis sync, ...)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cli_flags.hpp"
#include "command_registry.hpp"
#include "mla/otg/batch_csv.hpp"
#include "mla/otg/filtered.hpp"
#include "mla/otg/generator.hpp"
#include "mla/otg/online.hpp"
#include "mla/viz/svg_plot.hpp"

namespace {

using namespace mla::otg;

// ---------------------------------------------------------------------------------------------
// batch

constexpr const char* kOutputHeader =
    "case,axis,duration,p_end,v_end,a_end,max_abs_v,max_abs_a,max_abs_j,calc_ns,error";

std::string number(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// The state at the end of the last segment, integrated (not the held final state), and the
// extremes over the segment boundaries, their interior velocity extrema and >= 2000 samples.
struct Measured {
  Sample end;
  double max_v = 0.0, max_a = 0.0, max_j = 0.0;
};

Measured measure(const Trajectory& t) {
  Measured m;
  const State s0 = t.start();
  m.end = {s0.p, s0.v, s0.a, 0.0};
  if (t.segment_count() > 0) {
    const Segment& last = t.segment(t.segment_count() - 1);
    m.end = integrate(last.p, last.v, last.a, last.j, last.duration);
  }
  m.max_v = t.max_abs_velocity();
  m.max_a = t.max_abs_acceleration();
  m.max_j = t.max_abs_jerk();
  const int samples = 2000;
  for (int i = 0; i <= samples; ++i) {
    const Sample s = t.at(t.duration() * i / samples);
    m.max_v = std::max(m.max_v, std::fabs(s.v));
    m.max_a = std::max(m.max_a, std::fabs(s.a));
  }
  return m;
}

// The status message with the library's field names replaced by the CSV column names.
std::string describe_for_csv(Status status) {
  static const std::pair<const char*, const char*> columns[] = {
      {"start.p", "p0"}, {"start.v", "v0"}, {"start.a", "a0"}, {"v_max", "vmax"},
      {"a_max", "amax"}, {"d_max", "dmax"}, {"j_max", "jmax"}, {"q_min", "qmin"},
      {"q_max", "qmax"}, {"time_step", "--step"}};
  for (const auto& [field, column] : columns) {
    if (std::string(status.field) == field) status.field = column;
  }
  return describe(status);
}

template <class F>
double median_ns(F&& calculation) {
  std::vector<double> ns;
  for (int i = 0; i < 5; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    calculation();
    const auto t1 = std::chrono::steady_clock::now();
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
  }
  std::sort(ns.begin(), ns.end());
  return ns[2];
}

void print_error(std::ostream& out, const BatchProblem& row, int axis, const std::string& error,
                 bool mode_column = false) {
  out << csv_field(row.case_id) << ',' << axis << ",,,,,,,,," << csv_field(error)
      << (mode_column ? "," : "") << '\n';
}

// The options of `mla otg batch` beyond --sync.
struct BatchOptions {
  double step = 0.0;   // --step [s]: durations a multiple of it (0: none)
  bool phase = false;  // --phase: phase synchronization (a sync_mode column is added)
};

void print_result(std::ostream& out, const BatchProblem& row, int axis, const Trajectory& t,
                  double duration, double calc_ns, const char* mode) {
  const Measured m = measure(t);
  out << csv_field(row.case_id) << ',' << axis << ',' << number(duration) << ','
      << number(m.end.p) << ',' << number(m.end.v) << ',' << number(m.end.a) << ','
      << number(m.max_v) << ',' << number(m.max_a) << ',' << number(m.max_j) << ','
      << number(std::round(calc_ns)) << ',' << (mode ? std::string(",") + mode : "") << '\n';
}

int run_batch(bool sync, const BatchOptions& options, std::istream& in, std::ostream& out) {
  // The whole input is parsed (and refused on its first malformed line) before any solve.
  std::vector<BatchProblem> rows;
  try {
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    rows = parse_batch_csv(text);
  } catch (const std::invalid_argument& e) {
    std::cerr << "mla otg batch: " << e.what() << '\n';
    return 2;
  }
  out << kOutputHeader << (options.phase ? ",sync_mode" : "") << '\n';
  if (!sync) {
    for (const BatchProblem& row : rows) {
      Trajectory t;
      Status status;
      SyncResult result;
      const SyncOptions single{.time_step = options.step,
                               .ranges = row.has_range ? std::span(&row.range, 1)
                                                       : std::span<const PositionRange>{}};
      const double ns = median_ns([&] {
        status = options.step > 0.0 || row.has_range
                     ? generate_synchronized(std::span(&row.start, 1), std::span(&row.target, 1),
                                             std::span(&row.limits, 1), single,
                                             std::span(&t, 1), result)
                     : generate_time_optimal(row.start, row.target, row.limits, t);
      });
      status.axis = -1;  // one axis per row: the line names it
      if (!status.ok()) {
        print_error(out, row, 0,
                    "line " + std::to_string(row.line) + ": " + describe_for_csv(status));
      } else {
        print_result(out, row, 0, t, t.duration(), ns, nullptr);
      }
    }
    return 0;
  }
  // --sync: group rows by case, in order of first appearance.
  std::vector<std::string> order;
  std::map<std::string, std::vector<const BatchProblem*>> groups;
  for (const BatchProblem& row : rows) {
    if (!groups.count(row.case_id)) order.push_back(row.case_id);
    groups[row.case_id].push_back(&row);
  }
  for (const std::string& id : order) {
    const auto& group = groups[id];
    std::string error;
    if (group.size() > kMaxAxes) {
      error = "case has " + std::to_string(group.size()) + " axes; at most " +
              std::to_string(kMaxAxes);
    }
    std::vector<State> starts;
    std::vector<double> targets;
    std::vector<Limits> limits;
    std::vector<PositionRange> ranges;
    for (const BatchProblem* r : group) {
      starts.push_back(r->start);
      targets.push_back(r->target);
      limits.push_back(r->limits);
      if (r->has_range) ranges.push_back(r->range);
    }
    std::vector<Trajectory> trajectories(group.size());
    SyncResult result;
    double ns = 0.0;
    if (error.empty()) {
      Status status;
      const SyncOptions sync_options{.time_step = options.step, .phase = options.phase,
                                     .ranges = ranges};
      ns = median_ns([&] {
        status = generate_synchronized(starts, targets, limits, sync_options, trajectories,
                                       result);
      });
      if (!status.ok()) {
        const int axis = std::max(status.axis, 0);
        error = "line " + std::to_string(group[axis]->line) + ": " + describe_for_csv(status);
      }
    }
    for (std::size_t k = 0; k < group.size(); ++k) {
      if (!error.empty()) {
        print_error(out, *group[k], static_cast<int>(k), error, options.phase);
      } else {
        print_result(out, *group[k], static_cast<int>(k), trajectories[k], result.duration, ns,
                     options.phase ? to_string(result.mode) : nullptr);
      }
    }
  }
  return 0;
}

// ---------------------------------------------------------------------------------------------
// plot

using mla::viz::Figure;
using mla::viz::Panel;
using mla::viz::RefLine;
using mla::viz::Series;

struct Curves {
  std::vector<double> t, p, v, a, j;
  template <class Traj>
  static Curves of(const Traj& traj, double t_end, int n = 1500) {
    Curves c;
    for (int i = 0; i <= n; ++i) {
      const double t = t_end * i / n;
      const Sample s = traj.at(t);
      c.t.push_back(t);
      c.p.push_back(s.p);
      c.v.push_back(s.v);
      c.a.push_back(s.a);
      c.j.push_back(s.j);
    }
    return c;
  }
};

Figure kinematics_figure(const std::string& title, const std::vector<std::pair<std::string, Curves>>& curves,
                         const Limits& l, const std::string& unit) {
  Figure f;
  f.title = title;
  const char* names[] = {"position", "velocity", "acceleration", "jerk"};
  const std::string units[] = {unit, unit + "/s", unit + "/s^2", unit + "/s^3"};
  const double limits[] = {0.0, l.v_max, l.a_max, l.j_max};
  for (int k = 0; k < 4; ++k) {
    Panel p;
    p.title = names[k];
    p.x_label = "t [s]";
    p.y_label = std::string(names[k]) + " [" + units[k] + "]";
    for (const auto& [label, c] : curves) {
      const std::vector<double>* y[] = {&c.p, &c.v, &c.a, &c.j};
      p.series.push_back({label, c.t, *y[k]});
    }
    if (k > 0) {
      p.ref_lines.push_back({false, limits[k], "limit"});
      p.ref_lines.push_back({false, -limits[k], ""});
    }
    f.panels.push_back(p);
  }
  f.columns = 2;
  f.panel_width_px = 560;
  f.panel_height_px = 260;
  return f;
}

int run_plot(const std::string& out_dir) {
  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  std::vector<std::string> written;
  auto save = [&](const Figure& f, const std::string& name) {
    const fs::path path = fs::path(out_dir) / name;
    mla::viz::write_svg(f, path);
    written.push_back(path.string());
  };
  auto check = [](const Status& s) {
    if (!s.ok()) throw std::runtime_error(describe(s));
  };

  // 1. The thesis' Fig. 4.3 example: qe = 0.1 m, vm = 1 m/s, v0 = 0.4 m/s, am = dm = 16,
  //    jm = 250: time-optimal, fixed jerk time Tj = am/jm, and time-fixed T = 0.25 s.
  {
    const Limits l{.v_max = 1.0, .a_max = 16.0, .d_max = 16.0, .j_max = 250.0};
    const State s0{0.0, 0.4, 0.0};
    Trajectory optimal, fixed_time;
    FilteredTrajectory fixed_tj;
    check(generate_time_optimal(s0, 0.1, l, optimal));
    check(generate_filtered(s0, 0.1, l, {JerkPattern::ConstantJerk, 0.0, 0.0}, fixed_tj));
    check(generate_time_fixed(s0, 0.1, l, 0.25, fixed_time));
    const double t_end = 0.27;
    save(kinematics_figure("Thesis Fig. 4.3 example (qe 0.1 m, v0 0.4 m/s, am 16, jm 250)",
                           {{"time-optimal (" + std::string(to_string(optimal.info().type)) + ")",
                             Curves::of(optimal, t_end)},
                            {"fixed jerk time Tj = am/jm", Curves::of(fixed_tj, t_end)},
                            {"time-fixed T = 0.25 s", Curves::of(fixed_time, t_end)}},
                           l, "m"),
         "otg_fig4_3_example.svg");
  }
  // 2. A synchronized 7-axis move (iiwa-like joint limits, rad).
  {
    std::vector<State> starts{{0.0, 0.3, 0.0}, {0.5, 0.0, 0.0}, {-0.2, -0.4, 1.0}, {0, 0, 0},
                              {1.0, 0.2, -0.5}, {0, 0, 0}, {0.3, 0.0, 0.0}};
    std::vector<double> targets{1.2, -0.6, 0.8, 1.5, -0.4, 0.05, 2.0};
    const auto joint = [](double v_max, double a_max, double j_max) {
      return Limits{.v_max = v_max, .a_max = a_max, .d_max = a_max, .j_max = j_max};
    };
    std::vector<Limits> limits{joint(1.48, 3, 15), joint(1.48, 3, 15), joint(1.75, 3, 15),
                               joint(1.31, 3, 15), joint(2.27, 4, 20), joint(2.36, 4, 20),
                               joint(2.36, 4, 20)};
    std::vector<Trajectory> sync(7);
    double duration = 0.0;
    check(generate_synchronized(starts, targets, limits, sync, duration));
    std::vector<std::pair<std::string, Curves>> curves;
    for (int k = 0; k < 7; ++k) curves.push_back({"joint " + std::to_string(k + 1), Curves::of(sync[k], duration * 1.05)});
    Figure f = kinematics_figure("Synchronized 7-axis move: all joints end together at " +
                                     std::to_string(duration).substr(0, 5) + " s",
                                 curves, limits[0], "rad");
    for (auto& p : f.panels) p.ref_lines.clear();
    save(f, "otg_sync_7axis.svg");
  }
  // 3. Limits lowered during motion (Sec. 4.3): the online generator at 1 ms.
  {
    OnlineGenerator gen(1, 0.001);
    std::vector<State> s0{{0, 0, 0}};
    check(gen.reset(s0));
    std::vector<double> target{6.0};
    std::vector<Limits> limits{{.v_max = 1.0, .a_max = 1.0, .d_max = 1.0, .j_max = 2.0}};
    std::vector<Sample> out(1);
    Curves c;
    const double t_change = 3.0;
    for (int k = 0; k < 9000; ++k) {
      if (k == static_cast<int>(t_change / 0.001)) limits[0] = {.v_max = 0.4, .a_max = 0.5, .d_max = 0.5, .j_max = 1.0};
      check(gen.update(target, limits, out));
      c.t.push_back((k + 1) * 0.001);
      c.p.push_back(out[0].p);
      c.v.push_back(out[0].v);
      c.a.push_back(out[0].a);
      c.j.push_back(out[0].j);
    }
    Figure f = kinematics_figure("Online limit change at t = 3 s: v_max 1 -> 0.4 m/s, a_max 1 -> 0.5, "
                                 "j_max 2 -> 1 (Sec. 4.3)",
                                 {{"online reference", c}},
                                 {.v_max = 0.4, .a_max = 0.5, .d_max = 0.5, .j_max = 1.0}, "m");
    for (auto& p : f.panels) p.ref_lines.push_back({true, t_change, "limits lowered", "#d62728"});
    save(f, "otg_limit_change.svg");
  }
  // 4. A jerk-limited full stop from full speed, and the jerk patterns side by side.
  {
    const Limits l{.v_max = 1.0, .a_max = 1.0, .d_max = 1.0, .j_max = 2.0};
    Trajectory move, stop;
    check(generate_time_optimal({0, 0, 0}, 5.0, l, move));
    const double t_stop = 2.0;
    const Sample s = move.at(t_stop);
    check(generate_full_stop({s.p, s.v, s.a}, l, stop));
    Curves c = Curves::of(move, t_stop, 400);
    const Curves tail = Curves::of(stop, stop.duration() + 0.5, 400);
    for (std::size_t i = 0; i < tail.t.size(); ++i) {
      c.t.push_back(t_stop + tail.t[i]);
      c.p.push_back(tail.p[i]);
      c.v.push_back(tail.v[i]);
      c.a.push_back(tail.a[i]);
      c.j.push_back(tail.j[i]);
    }
    Figure f = kinematics_figure("Jerk-limited full stop at t = 2 s (Sec. 4.2.1)",
                                 {{"move then stop", c}, {"planned move", Curves::of(move, move.duration())}},
                                 l, "m");
    for (auto& p : f.panels) p.ref_lines.push_back({true, t_stop, "stop", "#d62728"});
    save(f, "otg_full_stop.svg");

    const Limits lp{.v_max = 0.5, .a_max = 0.6, .d_max = 0.6, .j_max = 1.5};
    FilteredTrajectory constant, sine, damped;
    check(generate_filtered({0, 0, 0}, 3.0, lp, {JerkPattern::ConstantJerk, 0.0, 0.0}, constant));
    check(generate_filtered({0, 0, 0}, 3.0, lp, {JerkPattern::SineSquared, 0.0, 0.0}, sine));
    check(generate_filtered({0, 0, 0}, 3.0, lp, FilterKernel::damped_for_mode(0.37, 0.02), damped));
    const double t_end = std::max({constant.duration(), sine.duration(), damped.duration()});
    save(kinematics_figure("Jerk patterns by filter coefficients (Sec. 4.1.3); damped jerk tuned "
                           "to 0.37 Hz, zeta 0.02",
                           {{"constant jerk", Curves::of(constant, t_end)},
                            {"sine-squared jerk", Curves::of(sine, t_end)},
                            {"damped jerk", Curves::of(damped, t_end)}},
                           lp, "m"),
         "otg_jerk_patterns.svg");
  }
  for (const auto& path : written) std::cout << path << '\n';
  return 0;
}

mla::cli::CommandRegistration reg{
    "otg", "jerk-limited trajectory generation (thesis Ch. 4): batch problems, figures",
    [](CLI::App& app) {
      app.require_subcommand(1);
      auto sync = std::make_shared<bool>(false);
      auto options = std::make_shared<BatchOptions>();
      auto out_dir = std::make_shared<std::string>("results/otg");
      CLI::App* batch = app.add_subcommand(
          "batch", std::string("solve CSV problems from stdin (header ") + kBatchHeader +
                       "), results as CSV on stdout (header " + kOutputHeader + ")");
      batch->add_flag("--sync", *sync,
                      "rows sharing a case form one synchronized multi-axis problem");
      batch->add_flag("--phase", options->phase,
                      "with --sync: phase synchronization (one straight line in joint space) "
                      "when the starts are collinear with the move, else time synchronization; "
                      "adds a sync_mode column (time, phase, time-fallback)");
      mla::cli::add_number(*batch, "--step", options->step, {kMinLimit, kMaxDuration},
                           "durations a multiple of this time step [s] (e.g. 0.03, the PLC "
                           "cycle); default: none");
      CLI::App* plot = app.add_subcommand("plot", "write the showcase figures (SVG)");
      plot->add_option("--out", *out_dir, "output folder")->capture_default_str();
      return std::function<int()>([=]() -> int {
        if (batch->parsed()) {
          if (options->phase && !*sync) {
            std::cerr << "mla otg batch: --phase needs --sync\n";
            return 2;
          }
          return run_batch(*sync, *options, std::cin, std::cout);
        }
        if (plot->parsed()) return run_plot(*out_dir);
        return 1;
      });
    }};

}  // namespace
