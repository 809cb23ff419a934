// openmla.sea: sea states and JONSWAP spectra, the vessels' RAOs, the two-vessel scene and the
// synthesis of its motion records into numpy arrays (mla/sea). SI units: m, s, rad, rad/s;
// spectra in m^2 s/rad; RAOs per metre of wave amplitude (rotations in rad/m).
#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include <complex>
#include <cstdint>
#include <optional>
#include <string>

#include "common.hpp"
#include "mla/sea/scene.hpp"
#include "mla/sea/spectrum.hpp"
#include "mla/sea/synthesis.hpp"
#include "mla/sea/vessel.hpp"

namespace mla::python {
namespace {

using namespace mla::sea;

// f applied to every element of `x`, the GIL released.
template <typename F>
py::array_t<double> map(const DoubleArray& x, F&& f) {
  py::array_t<double> out(std::vector<py::ssize_t>(x.shape(), x.shape() + x.ndim()));
  const double* in = x.data();
  double* o = out.mutable_data();
  const auto n = static_cast<std::size_t>(x.size());
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < n; ++i) o[i] = f(in[i]);
  }
  return out;
}

// A (len(omega), 6) complex array of f(omega_i).
template <typename F>
py::array_t<std::complex<double>> map6(const DoubleArray& omega, F&& f) {
  require(omega.ndim() == 1, "omega: expected a 1-D array of frequencies [rad/s]");
  const auto n = omega.shape(0);
  py::array_t<std::complex<double>> out({n, py::ssize_t{6}});
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const Vector6cd h = f(omega.at(i));
    for (int d = 0; d < 6; ++d) o(i, d) = h[d];
  }
  return out;
}

// The channels of a synthesized record: an (N, 6) array of the value (or rate, accel).
py::array_t<double> stack(const std::array<Channel, 6>& dof, int which) {
  const auto n = static_cast<py::ssize_t>(dof[0].value.size());
  py::array_t<double> out({n, py::ssize_t{6}});
  auto o = out.mutable_unchecked<2>();
  for (int d = 0; d < 6; ++d) {
    const Samples& s = which == 0 ? dof[d].value : which == 1 ? dof[d].rate : dof[d].accel;
    for (py::ssize_t i = 0; i < n; ++i) o(i, d) = s[static_cast<std::size_t>(i)];
  }
  return out;
}

py::dict record_dict(const MotionRecord& r) {
  py::dict d;
  d["seed"] = r.seed;
  d["dt_s"] = r.dt_s;
  d["t"] = to_array(r.t);
  d["eta"] = to_array(r.eta.value);
  d["flng"] = stack(r.flng, 0);
  d["lngc"] = stack(r.lngc, 0);
  d["relative"] = stack(r.relative.dof, 0);
  d["relative_rate"] = stack(r.relative.dof, 1);
  d["relative_accel"] = stack(r.relative.dof, 2);
  if (!r.arm_foot.empty()) d["arm_foot"] = stack(r.arm_foot.dof, 0);
  if (!r.manifold.empty()) d["manifold"] = stack(r.manifold.dof, 0);
  return d;
}

}  // namespace

void bind_sea(py::module_& m) {
  // The full-scale ranges of the scenario files' sea keys and of the flags (spectrum.hpp).
  const auto range = [](const ValueRange& r) { return py::make_tuple(r.lo, r.hi); };
  m.attr("HS_RANGE_M") = range(kHsRangeM);
  m.attr("PERIOD_RANGE_S") = range(kPeriodRangeS);
  m.attr("GAMMA_RANGE") = range(kGammaRange);
  m.attr("DIRECTION_RANGE_DEG") = range(kDirectionRangeDeg);
  m.attr("FROUDE_SCALE_RANGE") = range(kFroudeScaleRange);
  m.attr("SPREADING_S_RANGE") = range(kSpreadingSRange);
  m.attr("DIRECTIONS_RANGE") = py::make_tuple(kDirectionsMin, kDirectionsMax);
  py::class_<SeaState>(m, "SeaState",
                       "A sea state: Hs [m], one characteristic period [s] (period_kind 'tp', "
                       "'tz' or 't1'), JONSWAP gamma (None: the DNV rule) and the direction the "
                       "waves travel toward [rad] (pi/2: the thesis' beam sea).")
      .def(py::init([](double hs_m, double period_s, const std::string& period_kind,
                       std::optional<double> gamma, double direction_rad) {
             SeaState s;
             s.hs_m = hs_m;
             s.period_s = period_s;
             s.period_kind = period_kind_from_string(period_kind);
             s.gamma = gamma;
             s.direction_rad = direction_rad;
             s.validate();
             return s;
           }),
           py::arg("hs_m") = 2.0, py::arg("period_s") = 9.0, py::arg("period_kind") = "t1",
           py::arg("gamma") = std::nullopt, py::arg("direction_rad") = kPi / 2.0)
      .def_readonly("hs_m", &SeaState::hs_m)
      .def_readonly("period_s", &SeaState::period_s)
      .def_property_readonly("period_kind",
                             [](const SeaState& s) { return std::string(to_string(s.period_kind)); })
      .def_readonly("gamma", &SeaState::gamma)
      .def_readonly("direction_rad", &SeaState::direction_rad)
      .def_static("reference", &SeaState::reference,
                  "The thesis' reference sea state (Table 3.5): Hs 2 m, T1 9 s, beam sea.");

  py::class_<JonswapSpectrum>(m, "JonswapSpectrum",
                              "The JONSWAP spectrum of a sea state (DNV-RP-C205 3.5.5), m0 = "
                              "Hs^2/16 exactly.")
      .def(py::init<const SeaState&>(), py::arg("sea"))
      .def(
          "density",
          [](const JonswapSpectrum& s, const DoubleArray& omega) {
            return map(omega, [&](double w) { return s.density(w); });
          },
          py::arg("omega_rad_s"), "S(omega) [m^2 s/rad], vectorized over omega [rad/s].")
      .def(
          "density_hz",
          [](const JonswapSpectrum& s, const DoubleArray& f) {
            return map(f, [&](double x) { return s.density_hz(x); });
          },
          py::arg("frequency_hz"), "S(f) [m^2/Hz] = 2 pi S(omega).")
      .def("moment", &JonswapSpectrum::moment, py::arg("n"), "Spectral moment m_n, n = 0..3.")
      .def_property_readonly("hs_m", &JonswapSpectrum::hs_m)
      .def_property_readonly("gamma", &JonswapSpectrum::gamma)
      .def_property_readonly("tp_s", &JonswapSpectrum::tp_s)
      .def_property_readonly("tz_s", &JonswapSpectrum::tz_s)
      .def_property_readonly("t1_s", &JonswapSpectrum::t1_s)
      .def_property_readonly("omega_peak", &JonswapSpectrum::omega_peak, "[rad/s]");
  m.def("dnv_gamma", &dnv_gamma, py::arg("tp_s"), py::arg("hs_m"),
        "The DNV rule for gamma (DNV-RP-C205 3.5.5.5).");

  py::class_<ParametricHull>(m, "ParametricHull", "Main dimensions of a hull [m, s].")
      .def(py::init<>())
      .def_readwrite("name", &ParametricHull::name)
      .def_readwrite("length_m", &ParametricHull::length_m)
      .def_readwrite("beam_m", &ParametricHull::beam_m)
      .def_readwrite("draft_m", &ParametricHull::draft_m)
      .def_readwrite("block_coefficient", &ParametricHull::block_coefficient)
      .def_readwrite("roll_period_s", &ParametricHull::roll_period_s)
      .def_readwrite("roll_damping_ratio", &ParametricHull::roll_damping_ratio);
  m.def("reference_lngc_hull", &reference_lngc_hull, "The reference LNGC (246 x 46 x 10 m).");
  m.def("reference_flng_hull", &reference_flng_hull, "The reference FLNG hull.");

  py::class_<VesselModel>(m, "VesselModel", "A vessel's first-order RAOs (docs/sea.md).")
      .def_static(
          "parametric",
          [](const ParametricHull& h) {
            h.validate();
            return VesselModel::parametric(h);
          },
          py::arg("hull"), "Closed-form RAOs of a parametric hull.")
      .def(
          "rao",
          [](const VesselModel& v, const DoubleArray& omega, double beta_rad) {
            return map6(omega, [&](double w) { return v.rao(w, beta_rad); });
          },
          py::arg("omega_rad_s"), py::arg("beta_rad"),
          "Complex RAOs, shape (len(omega), 6): surge, sway, heave [m/m], roll, pitch, yaw "
          "[rad/m], for waves travelling toward beta [rad] in body axes.")
      .def("froude_scaled", &VesselModel::froude_scaled, py::arg("length_factor"))
      .def_property_readonly("name", &VesselModel::name)
      .def_property_readonly("length_m", &VesselModel::length_m)
      .def_property_readonly("beam_m", &VesselModel::beam_m)
      .def_property_readonly("draft_m", &VesselModel::draft_m)
      .def_property_readonly("roll_period_s", &VesselModel::roll_period_s);

  py::class_<Scene>(m, "Scene", "The FLNG, the LNGC moored alongside, one sea state, the layout.")
      .def_readwrite("sea", &Scene::sea, "The sea state (assign a SeaState).")
      .def_readonly("flng", &Scene::flng)
      .def_readonly("lngc", &Scene::lngc)
      .def_readonly("length_scale", &Scene::length_scale, "Model / full scale.")
      .def("froude_scaled", &Scene::froude_scaled, py::arg("length_factor"),
           "The scene Froude-scaled (0.25: the 1/4-scale scene of the OLAF).");
  m.def(
      "reference_scene", []() { return reference_scene(VesselModelSource::Parametric); },
      "The thesis' reference scene with the parametric vessels, full scale.");

  m.def(
      "synthesize",
      [](const Scene& scene, double duration_s, double dt_s, std::uint64_t seed,
         const std::string& amplitudes) {
        SynthesisOptions o;
        o.duration_s = duration_s;
        o.dt_s = dt_s;
        if (amplitudes == "rayleigh") {
          o.amplitudes = AmplitudeKind::Rayleigh;
        } else if (amplitudes == "deterministic") {
          o.amplitudes = AmplitudeKind::Deterministic;
        } else {
          throw std::invalid_argument("amplitudes: expected rayleigh or deterministic, got '" +
                                      amplitudes + "'");
        }
        o.validate();
        scene.sea.validate();
        MotionRecord r;
        {
          py::gil_scoped_release release;
          r = synthesize_record(scene, o, seed);
        }
        return record_dict(r);
      },
      py::arg("scene"), py::arg("duration_s"), py::arg("dt_s"), py::arg("seed"),
      py::arg("amplitudes") = "rayleigh",
      "A motion record of the scene (inverse FFT, thesis Sec. 3.3.2) as a dict of arrays: t, "
      "eta (N,), flng and lngc (N, 6: surge..yaw), relative (0_P_m, N x 6: x, y, z, roll, "
      "pitch, yaw) with relative_rate and relative_accel, arm_foot and manifold (R_r). The same "
      "seed gives the record of `mla sea --seed`. The GIL is released.");
  m.def(
      "scene_transfer",
      [](const Scene& scene, const DoubleArray& omega) {
        py::dict d;
        d["flng"] = map6(omega, [&](double w) { return scene_transfer(scene, w).flng; });
        d["lngc"] = map6(omega, [&](double w) { return scene_transfer(scene, w).lngc; });
        d["relative"] = map6(omega, [&](double w) { return scene_transfer(scene, w).relative; });
        return d;
      },
      py::arg("scene"), py::arg("omega_rad_s"),
      "The scene's transfer functions per metre of wave amplitude for its sea direction: dict of "
      "(len(omega), 6) complex arrays flng, lngc, relative (0_P_m, linearized).");
}

}  // namespace mla::python
