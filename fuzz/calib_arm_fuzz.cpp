// Fuzz harness of the calibrated arm files (mla/calib/calibration_file.hpp): any text is either
// refused with a std::invalid_argument, or gives a nominal arm and a finite calibrated geometry
// whose section, written again and read back, gives the same geometry: the DH deviations and
// the compliances to 1e-12 (they pass through degrees), the tool and base poses to 1e-9.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "mla/calib/calibration_file.hpp"

namespace {

bool finite(const mla::calib::CalibratedGeometry& g) {
  for (double v : g.dh_deviation) {
    if (!std::isfinite(v)) return false;
  }
  for (double v : g.compliance_rad_per_nm) {
    if (!std::isfinite(v)) return false;
  }
  return g.tool_deviation.matrix().allFinite() && g.X_m0.matrix().allFinite();
}

bool same(const mla::calib::CalibratedGeometry& a, const mla::calib::CalibratedGeometry& b) {
  if (a.joint_count != b.joint_count) return false;
  for (std::size_t i = 0; i < a.dh_deviation.size(); ++i) {
    if (std::fabs(a.dh_deviation[i] - b.dh_deviation[i]) >
        1e-12 * (1.0 + std::fabs(a.dh_deviation[i])))
      return false;
  }
  for (std::size_t i = 0; i < a.compliance_rad_per_nm.size(); ++i) {
    if (a.compliance_rad_per_nm[i] != b.compliance_rad_per_nm[i]) return false;
  }
  const double scale = 1.0 + a.X_m0.translation().norm() + a.tool_deviation.translation().norm();
  return (a.tool_deviation.matrix() - b.tool_deviation.matrix()).cwiseAbs().maxCoeff() <=
             1e-9 * scale &&
         (a.X_m0.matrix() - b.X_m0.matrix()).cwiseAbs().maxCoeff() <= 1e-9 * scale;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  mla::calib::CalibratedArm arm;
  try {
    arm = mla::calib::parse_calibrated_arm(text, "fuzz.yaml");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  if (!finite(arm.geometry)) __builtin_trap();  // an accepted section must be finite
  // What mla calib identify would write for this arm and geometry must be read back as it.
  const std::string again =
      mla::calib::calibrated_arm_text(arm.nominal_text, arm.geometry, arm.note);
  mla::calib::CalibratedArm back;
  try {
    back = mla::calib::parse_calibrated_arm(again, "again.yaml");
  } catch (const std::invalid_argument&) {
    __builtin_trap();  // the writer's own output refused
  }
  if (!same(arm.geometry, back.geometry)) __builtin_trap();
  return 0;
}
