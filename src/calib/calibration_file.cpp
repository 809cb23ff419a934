#include "mla/calib/calibration_file.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "mla/kin/calibration.hpp"

namespace mla::calib {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v == 0.0 ? 0.0 : v);  // no "-0"
  return buf;
}

std::string pose_text(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d rpy = kin::rpy_from_rotation(X.linear()) / kDeg;
  const Eigen::Vector3d t = X.translation();
  return "{xyz_m: [" + g17(t[0]) + ", " + g17(t[1]) + ", " + g17(t[2]) + "], rpy_deg: [" +
         g17(rpy[0]) + ", " + g17(rpy[1]) + ", " + g17(rpy[2]) + "]}";
}

// Offset of the line starting with "calibration:" at column 0, npos if none.
std::size_t section_start(std::string_view text) noexcept {
  std::size_t pos = 0;
  while (pos < text.size()) {
    if (text.substr(pos).starts_with("calibration:")) return pos;
    const std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) break;
    pos = eol + 1;
  }
  return std::string_view::npos;
}

}  // namespace

std::string calibration_section(const CalibratedGeometry& g, const std::string& note) {
  std::ostringstream out;
  out << "calibration:              # identified by mla calib identify (docs/calib.md)\n";
  std::string quoted;
  for (char c : note) {
    if (c == '"' || c == '\\') quoted += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) quoted += c;
  }
  out << "  source: \"" << quoted << "\"\n";
  out << "  dh_deviation:           # added to the nominal rows, chain order\n";
  for (int j = 0; j < g.joint_count; ++j) {
    const double* d = g.dh_deviation.data() + j * kPerJoint;
    out << "    - {alpha_deg: " << g17(d[0] / kDeg) << ", d_m: " << g17(d[1])
        << ", theta_deg: " << g17(d[2] / kDeg) << ", r_m: " << g17(d[3])
        << ", beta_deg: " << g17(d[4] / kDeg) << "}\n";
  }
  out << "  tool_deviation: " << pose_text(g.tool_deviation) << "   # X_n_tool <- X_n_tool * Delta\n";
  out << "  base_frame: " << pose_text(g.X_m0) << "   # pose of R_0 in the instrument frame R_m\n";
  out << "  compliance_rad_per_Nm: [";
  for (int j = 0; j < g.joint_count; ++j)
    out << (j ? ", " : "") << g17(g.compliance_rad_per_nm[static_cast<std::size_t>(j)]);
  out << "]\n";
  return out.str();
}

bool has_calibration_section(std::string_view text) noexcept {
  return section_start(text) != std::string_view::npos;
}

std::string calibrated_arm_text(std::string_view original, const CalibratedGeometry& g,
                                const std::string& note) {
  if (has_calibration_section(original))
    throw std::invalid_argument("the arm file already has a calibration section: identify from "
                                "the nominal arm file");
  std::string text(original);
  if (!text.empty() && text.back() != '\n') text += '\n';
  return text + calibration_section(g, note);
}

// The section is read by the arm files' own reader (kin::parse_arm, mla/kin/calibration.hpp), so
// that a file this accepts is one the kinematics, the simulations and the controller accept.
CalibratedArm parse_calibrated_arm(std::string_view text, const std::string& source) {
  const std::size_t start = section_start(text);
  if (start == std::string_view::npos)
    throw std::invalid_argument(source + ": no calibration section (a `calibration:` key at the "
                                         "end of the arm file, written by mla calib identify)");
  CalibratedArm out;
  out.nominal_text = std::string(text.substr(0, start));
  out.nominal = kin::parse_arm(out.nominal_text, source);
  const kin::AnyArmModel calibrated = kin::parse_arm(text, source);
  const kin::ArmCalibration* section = std::visit(
      [](const auto& m) { return m.calibration ? &*m.calibration : nullptr; }, calibrated);
  if (section == nullptr)  // a "calibration:" line that is not the document's key
    throw std::invalid_argument(source + ": the `calibration:` line is not a top-level key");
  const kin::ArmCalibration& c = *section;
  out.note = c.source;
  CalibratedGeometry& g = out.geometry;
  g.joint_count = c.joint_count;
  for (int j = 0; j < c.joint_count; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const kin::DhJoint& d = c.dh_deviation[k];
    double* row = g.dh_deviation.data() + j * kPerJoint;
    row[0] = d.alpha_rad;
    row[1] = d.d_m;
    row[2] = d.theta_offset_rad;
    row[3] = d.r_m;
    row[4] = d.beta_rad;
    g.compliance_rad_per_nm[k] = c.compliance_rad_per_Nm[k];
  }
  g.tool_deviation = c.tool_deviation;
  g.X_m0 = c.X_m0;
  return out;
}

}  // namespace mla::calib
