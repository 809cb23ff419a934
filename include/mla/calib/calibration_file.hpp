// The `calibration:` section of an arm file (docs/calib.md, docs/kin.md): the identified
// deviations of the DH rows (added to the nominal rows), the tool deviation
// (X_n_tool <- X_n_tool * Delta), the base frame (pose of R_0 in the instrument frame R_m) and
// the joint compliances. Poses are {xyz_m, rpy_deg} = Trans(xyz) * Rz(yaw) Ry(pitch) Rx(roll);
// numbers have 17 significant digits, so that a file round-trips to the last bit.
#pragma once

#include <string>
#include <string_view>

#include "mla/calib/model.hpp"
#include "mla/kin/arm_file.hpp"

namespace mla::calib {

// The section's text (starting with "calibration:"), for the model's joint count.
[[nodiscard]] std::string calibration_section(const CalibratedGeometry& geometry,
                                              const std::string& source_note);

// The original arm file's text with the section appended at its end. Throws
// std::invalid_argument when the text already has a calibration section.
[[nodiscard]] std::string calibrated_arm_text(std::string_view original_text,
                                              const CalibratedGeometry& geometry,
                                              const std::string& source_note);

// An arm file with a calibration section: the nominal arm (the text before the section) and
// the geometry of the section, read by the arm files' reader (kin::parse_arm): unknown keys,
// wrong counts, non-finite or out-of-range numbers are errors naming `source`, the line and
// the key.
struct CalibratedArm {
  kin::AnyArmModel nominal;
  CalibratedGeometry geometry;
  std::string note;  // `source:` of the section
  std::string nominal_text;
};
[[nodiscard]] CalibratedArm parse_calibrated_arm(std::string_view text, const std::string& source);
// Whether the text has a top-level `calibration:` key.
[[nodiscard]] bool has_calibration_section(std::string_view text) noexcept;

}  // namespace mla::calib
