// The openmla extension module: one submodule per library module (otg, sea, kin, predict, plan,
// sim). The pure-Python package (python/openmla/) re-exports them with their docstrings.
// C++ exceptions keep their messages: std::invalid_argument becomes ValueError, std::runtime_error
// RuntimeError (pybind11's translation), so the file, line and field names reach the user.
#include "common.hpp"

PYBIND11_MODULE(_openmla, m) {
  m.doc() = "OpenMLA bindings (the C++ library of the marine loading arm).";
  auto otg = m.def_submodule("otg", "Jerk-limited time-optimal trajectories (thesis Ch. 4).");
  mla::python::bind_otg(otg);
  auto sea = m.def_submodule("sea", "Sea states, RAOs and motion synthesis (thesis Sec. 3.3.2).");
  mla::python::bind_sea(sea);
  auto kin = m.def_submodule("kin", "Loading-arm kinematics: forward and inverse (thesis App. A).");
  mla::python::bind_kin(kin);
  auto predict = m.def_submodule("predict", "Prediction of the manifold motion (thesis Sec. 5.2).");
  mla::python::bind_predict(predict);
  auto plan = m.def_submodule("plan", "The predictive planner (thesis Sec. 5.1).");
  mla::python::bind_plan(plan);
  auto sim = m.def_submodule("sim", "Pursuit and closed-loop connection simulations (thesis 5.3).");
  mla::python::bind_sim(sim);
}
