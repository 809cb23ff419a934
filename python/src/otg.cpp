// openmla.otg: the trajectory generator of mla/otg (time-optimal, time-fixed, synchronized,
// full stop, the online generator). Units are those of the axis (m, m/s, m/s^2, m/s^3 or rad,
// rad/s, ...). A generator status that is not Ok raises ValueError with otg::describe's text,
// which names the offending input ("j_max = -1 must be positive").
#include <pybind11/stl.h>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.hpp"
#include "mla/otg/generator.hpp"
#include "mla/otg/online.hpp"

namespace mla::python {
namespace {

using otg::Limits;
using otg::State;
using otg::Trajectory;

void check(const otg::Status& status) {
  if (!status.ok()) throw std::invalid_argument(otg::describe(status));
}

State to_state(const std::array<double, 3>& s) { return {s[0], s[1], s[2]}; }
Limits to_limits(const std::array<double, 4>& l) { return {l[0], l[1], l[2], l[3]}; }

// Samples (p, v, a, j) at every time of `t`: a float gives a tuple, an array an array of shape
// t.shape + (4,).
py::object sample(const Trajectory& trajectory, const py::object& t) {
  if (py::isinstance<py::float_>(t) || py::isinstance<py::int_>(t)) {
    const otg::Sample s = trajectory.at(t.cast<double>());
    return py::make_tuple(s.p, s.v, s.a, s.j);
  }
  const DoubleArray times = t.cast<DoubleArray>();
  std::vector<py::ssize_t> shape(times.shape(), times.shape() + times.ndim());
  shape.push_back(4);
  py::array_t<double> out(shape);
  const double* in = times.data();
  double* o = out.mutable_data();
  const auto n = static_cast<std::size_t>(times.size());
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < n; ++i) {
      const otg::Sample s = trajectory.at(in[i]);
      o[4 * i] = s.p;
      o[4 * i + 1] = s.v;
      o[4 * i + 2] = s.a;
      o[4 * i + 3] = s.j;
    }
  }
  return out;
}

std::vector<Limits> limits_list(const std::vector<std::array<double, 4>>& limits) {
  std::vector<Limits> out;
  out.reserve(limits.size());
  for (const auto& l : limits) out.push_back(to_limits(l));
  return out;
}

}  // namespace

void bind_otg(py::module_& m) {
  py::class_<Trajectory>(m, "Trajectory",
                         "A jerk-limited trajectory in closed form (constant-jerk segments).")
      .def_property_readonly("duration", &Trajectory::duration, "Duration to rest at the target [s].")
      .def("at", &sample, py::arg("t"),
           "State at time(s) t [s]: (p, v, a, j) for a number, an array of shape t.shape + (4,) "
           "for an array (columns p, v, a, j). Clamped outside [0, duration].")
      .def_property_readonly(
          "start", [](const Trajectory& tr) { return py::make_tuple(tr.start().p, tr.start().v, tr.start().a); },
          "Start state (p, v, a).")
      .def_property_readonly(
          "end", [](const Trajectory& tr) { return py::make_tuple(tr.end().p, tr.end().v, tr.end().a); },
          "Final state (p, v, a), at rest.")
      .def_property_readonly(
          "profile", [](const Trajectory& tr) { return std::string(otg::to_string(tr.info().type)); },
          "Profile family of the thesis' decision table (Fig. 4.13), e.g. 'I', 'III-a'.")
      .def_property_readonly(
          "segments",
          [](const Trajectory& tr) {
            py::array_t<double> out({static_cast<py::ssize_t>(tr.segment_count()), py::ssize_t{6}});
            auto o = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < tr.segment_count(); ++i) {
              const otg::Segment& s = tr.segment(i);
              const auto r = static_cast<py::ssize_t>(i);
              o(r, 0) = s.t0, o(r, 1) = s.duration, o(r, 2) = s.p, o(r, 3) = s.v, o(r, 4) = s.a,
                    o(r, 5) = s.j;
            }
            return out;
          },
          "The constant-jerk pieces, one row each: t0, duration, p, v, a, j.")
      .def("max_abs_velocity", &Trajectory::max_abs_velocity, "Largest |v| over the trajectory.")
      .def("max_abs_acceleration", &Trajectory::max_abs_acceleration, "Largest |a|.")
      .def("max_abs_jerk", &Trajectory::max_abs_jerk, "Largest |j|.");

  m.def(
      "time_optimal",
      [](const std::array<double, 3>& start, double target, const std::array<double, 4>& limits) {
        Trajectory out;
        check(otg::generate_time_optimal(to_state(start), target, to_limits(limits), out));
        return out;
      },
      py::arg("start"), py::arg("target"), py::arg("limits"),
      "Time-optimal trajectory from start = (p, v, a) to rest at target within limits = (v_max, "
      "a_max, d_max, j_max) (thesis Sec. 4.1-4.3). ValueError names a bad input.");
  m.def(
      "time_fixed",
      [](const std::array<double, 3>& start, double target, const std::array<double, 4>& limits,
         double duration) {
        Trajectory out;
        check(otg::generate_time_fixed(to_state(start), target, to_limits(limits), duration, out));
        return out;
      },
      py::arg("start"), py::arg("target"), py::arg("limits"), py::arg("duration"),
      "Trajectory to rest at target lasting exactly `duration` seconds (Sec. 4.4); at least the "
      "time-optimal duration (earliest_feasible_duration tells the first feasible one).");
  m.def(
      "earliest_feasible_duration",
      [](const std::array<double, 3>& start, double target, const std::array<double, 4>& limits,
         double at_least) {
        const double d =
            otg::earliest_feasible_duration(to_state(start), target, to_limits(limits), at_least);
        if (d < 0.0) check(otg::validate(to_state(start), target, to_limits(limits)));
        if (d < 0.0) throw std::invalid_argument("at_least = " + std::to_string(at_least) + ": invalid");
        return d;
      },
      py::arg("start"), py::arg("target"), py::arg("limits"), py::arg("at_least") = 0.0,
      "Earliest duration >= at_least [s] that time_fixed accepts.");
  m.def(
      "full_stop",
      [](const std::array<double, 3>& start, const std::array<double, 4>& limits) {
        Trajectory out;
        check(otg::generate_full_stop(to_state(start), to_limits(limits), out));
        return out;
      },
      py::arg("start"), py::arg("limits"), "Jerk-limited full stop from any state (Sec. 4.2.1).");
  m.def(
      "stop_position",
      [](const std::array<double, 3>& start, const std::array<double, 4>& limits) {
        check(otg::validate(to_limits(limits)));
        return otg::stop_position(to_state(start), to_limits(limits));
      },
      py::arg("start"), py::arg("limits"), "Position where the full stop ends (q_stop, eq. 4.14).");
  m.def(
      "synchronized",
      [](const std::vector<std::array<double, 3>>& starts, const std::vector<double>& targets,
         const std::vector<std::array<double, 4>>& limits) {
        require(starts.size() == targets.size() && starts.size() == limits.size(),
                "synchronized: starts, targets and limits must have one entry per axis (got " +
                    std::to_string(starts.size()) + ", " + std::to_string(targets.size()) + ", " +
                    std::to_string(limits.size()) + ")");
        std::vector<State> s;
        for (const auto& x : starts) s.push_back(to_state(x));
        const std::vector<Limits> l = limits_list(limits);
        std::vector<Trajectory> out(s.size());
        double duration = 0.0;
        check(otg::generate_synchronized(s, targets, l, out, duration));
        return py::make_tuple(out, duration);
      },
      py::arg("starts"), py::arg("targets"), py::arg("limits"),
      "Multi-axis move where every axis reaches its target at the same instant (Sec. 4.4, eq. "
      "4.23). Returns (trajectories, duration).");

  py::class_<otg::OnlineGenerator>(
      m, "OnlineGenerator",
      "The online generator a controller calls every cycle (Sec. 4.2.4): replans from its current "
      "state when a target or a limit changes.")
      .def(py::init<std::size_t, double, bool>(), py::arg("axes"), py::arg("cycle_s"),
           py::arg("synchronize") = false,
           "axes in [1, 16]; cycle_s the controller period [s]. ValueError names a bad argument.")
      .def(
          "reset",
          [](otg::OnlineGenerator& g, const std::vector<std::array<double, 3>>& states) {
            std::vector<State> s;
            for (const auto& x : states) s.push_back(to_state(x));
            check(g.reset(s));
          },
          py::arg("states"), "Sets and holds the current state (p, v, a) of every axis.")
      .def(
          "update",
          [](otg::OnlineGenerator& g, const std::vector<double>& targets,
             const std::vector<std::array<double, 4>>& limits) {
            const std::vector<Limits> l = limits_list(limits);
            std::vector<otg::Sample> out(g.axes());
            check(g.update(targets, l, out));
            py::array_t<double> a({static_cast<py::ssize_t>(g.axes()), py::ssize_t{4}});
            auto o = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < out.size(); ++i) {
              const auto r = static_cast<py::ssize_t>(i);
              o(r, 0) = out[i].p, o(r, 1) = out[i].v, o(r, 2) = out[i].a, o(r, 3) = out[i].j;
            }
            return a;
          },
          py::arg("targets"), py::arg("limits"),
          "One cycle toward the targets within the limits; returns the new references, one row "
          "(p, v, a, j) per axis. ValueError names a refused target or limit (the previous "
          "trajectory went on).")
      .def(
          "run",
          [](otg::OnlineGenerator& g, const DoubleArray& targets,
             const std::vector<std::array<double, 4>>& limits) {
            require(targets.ndim() == 2 && static_cast<std::size_t>(targets.shape(1)) == g.axes(),
                    "run: targets must have shape (cycles, " + std::to_string(g.axes()) + ")");
            const std::vector<Limits> l = limits_list(limits);
            const auto cycles = targets.shape(0);
            py::array_t<double> a({cycles, static_cast<py::ssize_t>(g.axes()), py::ssize_t{4}});
            double* o = a.mutable_data();
            const double* in = targets.data();
            const std::size_t axes = g.axes();
            otg::Status failed;
            py::ssize_t failed_at = -1;
            {
              py::gil_scoped_release release;
              std::vector<otg::Sample> out(axes);
              for (py::ssize_t k = 0; k < cycles; ++k) {
                const otg::Status s = g.update(
                    std::span<const double>(in + static_cast<std::size_t>(k) * axes, axes), l, out);
                if (!s.ok()) {
                  failed = s;
                  failed_at = k;
                  break;
                }
                for (std::size_t i = 0; i < axes; ++i) {
                  double* row = o + (static_cast<std::size_t>(k) * axes + i) * 4;
                  row[0] = out[i].p, row[1] = out[i].v, row[2] = out[i].a, row[3] = out[i].j;
                }
              }
            }
            if (failed_at >= 0) {
              throw std::invalid_argument("cycle " + std::to_string(failed_at) + ": " +
                                          otg::describe(failed));
            }
            return a;
          },
          py::arg("targets"), py::arg("limits"),
          "update() for every row of targets (shape (cycles, axes)) with fixed limits; returns "
          "the references, shape (cycles, axes, 4). The GIL is released.")
      .def(
          "stop",
          [](otg::OnlineGenerator& g, const std::vector<std::array<double, 4>>& limits) {
            check(g.stop(limits_list(limits)));
          },
          py::arg("limits"), "Jerk-limited full stop of every axis until release_stop().")
      .def("release_stop", &otg::OnlineGenerator::release_stop)
      .def_property_readonly("stopping", &otg::OnlineGenerator::stopping)
      .def_property_readonly("replans", &otg::OnlineGenerator::replans)
      .def_property_readonly("axes", &otg::OnlineGenerator::axes)
      .def_property_readonly("cycle", &otg::OnlineGenerator::cycle, "Controller period [s].")
      .def(
          "trajectory",
          [](const otg::OnlineGenerator& g, std::size_t axis) {
            require(axis < g.axes(), "axis = " + std::to_string(axis) + " out of range");
            return g.trajectory(axis);
          },
          py::arg("axis"), "The trajectory an axis follows (a copy).");
}

}  // namespace mla::python
