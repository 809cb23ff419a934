// openmla.kin: the loading arms (DCMA, OLAF or an arm file): forward kinematics of the coupler
// and the closed-form inverse kinematics (mla/kin/loading_arm.hpp). Joint readings in rad in the
// order phi, alpha, beta, theta, gamma; poses are 4x4 homogeneous matrices X_0c (R_c in R_0,
// metres); the FLNG attitude is (roll, pitch, yaw) [rad], ZYX.
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <variant>

#include "common.hpp"
#include "mla/kin/arm_file.hpp"
#include "mla/kin/loading_arm.hpp"

namespace mla::python {
namespace {

using kin::ArmModel;

// A target without an inverse kinematics solution (openmla.kin.IkError, a ValueError).
struct IkFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

kin::FlngAttitude attitude_of(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

kin::JointReadings readings_of(const double* q) {
  kin::JointReadings r;
  for (int i = 0; i < kin::kArmJointCount; ++i) r[i] = q[i];
  return r;
}

void write_pose(const Eigen::Isometry3d& X, double* out) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[4 * r + c] = X.matrix()(r, c);
}

py::array_t<double> readings_array(const kin::JointReadings& r) {
  py::array_t<double> out(kin::kArmJointCount);
  for (int i = 0; i < kin::kArmJointCount; ++i) out.mutable_at(i) = r[i];
  return out;
}

ArmModel load_arm(const std::string& name_or_path) {
  if (!kin::builtin_arm_yaml(name_or_path).empty()) {
    return kin::load_builtin_loading_arm(name_or_path);
  }
  kin::AnyArmModel any = kin::load_arm_file(name_or_path);
  if (auto* m = std::get_if<ArmModel>(&any)) return std::move(*m);
  throw std::invalid_argument(name_or_path +
                              ": a serial robot; openmla.kin binds the loading arms only");
}

}  // namespace

void bind_kin(py::module_& m) {
  py::register_exception<IkFailure>(m, "IkError", PyExc_ValueError);
  m.attr("IkError").attr("__doc__") =
      "A target pose without an inverse-kinematics solution; the message says why (out of "
      "reach, singular, outside a joint range) with the numbers.";

  py::class_<ArmModel>(m, "ArmModel", "A loading arm (arm file, docs/kin.md). Immutable.")
      .def_readonly("name", &ArmModel::name)
      .def_readonly("description", &ArmModel::description)
      .def_readonly("source", &ArmModel::source)
      .def_readonly("scale", &ArmModel::scale, "Geometric scale (0.25: OLAF).")
      .def_readonly("position_tolerance_m", &ArmModel::position_tolerance_m)
      .def_property_readonly("parking_rad", [](const ArmModel& a) { return readings_array(a.parking); })
      .def_property_readonly(
          "joints",
          [](const ArmModel& a) {
            py::list out;
            for (const auto& j : a.joints) {
              py::dict d;
              d["name"] = j.name;
              d["min_rad"] = j.min_rad;
              d["max_rad"] = j.max_rad;
              d["actuated"] = j.actuated;
              d["velocity_max_rad_s"] = j.velocity_max_rad_s;
              d["acceleration_max_rad_s2"] = j.acceleration_max_rad_s2;
              d["jerk_max_rad_s3"] = j.jerk_max_rad_s3;
              out.append(d);
            }
            return out;
          },
          "The five joints (phi, alpha, beta, theta, gamma): range and Table 5.5 limits.")
      .def_property_readonly(
          "flanging_area",
          [](const ArmModel& a) {
            const auto& f = a.flanging_area;
            return py::make_tuple(to_array(std::array<double, 3>{f.min_m.x(), f.min_m.y(), f.min_m.z()}),
                                  to_array(std::array<double, 3>{f.max_m.x(), f.max_m.y(), f.max_m.z()}));
          },
          "(min, max) corners of the flanging area in R_0 [m].");

  m.def("load_arm", &load_arm, py::arg("name_or_path"),
        "A built-in arm ('dcma', 'olaf') or a loading-arm file. ValueError names the file, line "
        "and key of a bad file.");
  m.def("builtin_arm_names", &kin::builtin_arm_names);

  m.def(
      "fk",
      [](const ArmModel& arm, const DoubleArray& joints_rad, const std::array<double, 3>& attitude) {
        const kin::FlngAttitude att = attitude_of(attitude);
        const py::ssize_t nd = joints_rad.ndim();
        require((nd == 1 || nd == 2) && joints_rad.shape(nd - 1) == kin::kArmJointCount,
                "joints_rad: expected shape (5,) or (N, 5) (phi, alpha, beta, theta, gamma [rad])");
        const py::ssize_t n = nd == 1 ? 1 : joints_rad.shape(0);
        std::vector<py::ssize_t> shape;
        if (nd == 2) shape.push_back(n);
        shape.push_back(4);
        shape.push_back(4);
        py::array_t<double> out(shape);
        const double* q = joints_rad.data();
        double* o = out.mutable_data();
        for (py::ssize_t i = 0; i < n; ++i) {
          for (int k = 0; k < kin::kArmJointCount; ++k) {
            require(std::isfinite(q[i * kin::kArmJointCount + k]),
                    "joints_rad: every value must be finite");
          }
        }
        {
          py::gil_scoped_release release;
          for (py::ssize_t i = 0; i < n; ++i) {
            write_pose(kin::forward_kinematics(arm, readings_of(q + i * kin::kArmJointCount), att),
                       o + 16 * i);
          }
        }
        return out;
      },
      py::arg("arm"), py::arg("joints_rad"), py::arg("attitude") = std::array<double, 3>{0, 0, 0},
      "Pose X_0c (4x4) of the coupler for readings (5,) [rad], or (N, 4, 4) for (N, 5).");

  m.def(
      "ik",
      [](const ArmModel& arm, const DoubleArray& pose, const std::array<double, 3>& attitude) {
        require(pose.ndim() == 2 && pose.shape(0) == 4 && pose.shape(1) == 4,
                "pose: expected a 4x4 homogeneous matrix X_0c");
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 4; ++c) X.matrix()(r, c) = pose.at(r, c);
        const kin::IkResult ik = kin::inverse_kinematics(arm, X, attitude_of(attitude));
        if (!ik.ok()) {
          throw IkFailure("inverse kinematics of '" + arm.name + "': " +
                                   kin::to_string(ik.status) + ": " + ik.message.data());
        }
        py::dict d;
        d["joints_rad"] = readings_array(ik.physical().readings);
        py::list branches;
        for (int b = 0; b < ik.branch_count; ++b) {
          const kin::IkBranch& br = ik.branches[static_cast<std::size_t>(b)];
          py::dict e;
          e["joints_rad"] = readings_array(br.readings);
          e["physical"] = b == ik.physical_branch;
          e["front"] = br.front;
          e["elbow_down"] = br.elbow_down;
          e["within_limits"] = br.within_limits;
          branches.append(e);
        }
        d["branches"] = branches;
        d["iterations"] = ik.iterations;
        return d;
      },
      py::arg("arm"), py::arg("pose"), py::arg("attitude") = std::array<double, 3>{0, 0, 0},
      "Closed-form inverse kinematics (App. A) of a target pose X_0c (4x4): dict with joints_rad "
      "(the physical branch, (5,)), branches and iterations. IkError (a ValueError) says why a "
      "target has no solution.");
  m.def(
      "target_in_front_of_manifold",
      [](const DoubleArray& pose, double d_p_m) {
        require(pose.ndim() == 2 && pose.shape(0) == 4 && pose.shape(1) == 4,
                "pose: expected a 4x4 homogeneous matrix X_0m");
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 4; ++c) X.matrix()(r, c) = pose.at(r, c);
        py::array_t<double> out({4, 4});
        write_pose(kin::target_in_front_of_manifold(X, d_p_m), out.mutable_data());
        return out;
      },
      py::arg("pose"), py::arg("d_p_m"), "Eq. 1.1: X_t = X_m + d_p y_0 [m].");
}

}  // namespace mla::python
