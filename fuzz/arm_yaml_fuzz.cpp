// Fuzz harness of the arm files (mla/kin/arm_file.hpp): any text is either refused with a
// std::invalid_argument or gives a model whose forward kinematics at its parking (or home)
// pose is finite, and whose inertial data, when given, make a valid multibody model (mla::dyn)
// with finite joint torques there.
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "mla/dyn/arms.hpp"
#include "mla/kin/arm_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  mla::kin::AnyArmModel model;
  try {
    model = mla::kin::parse_arm(text, "fuzz.yaml");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  namespace dyn = mla::dyn;
  bool finite = true;
  if (const auto* arm = std::get_if<mla::kin::ArmModel>(&model)) {
    finite = mla::kin::forward_kinematics(*arm, arm->parking, {}).matrix().allFinite();
    if (arm->inertia) {  // an accepted arm file gives a model: loading_arm_multibody never throws
      const dyn::Multibody m = dyn::loading_arm_multibody(*arm);
      const dyn::Coordinates q = dyn::coordinates_from_readings(arm->parking, {});
      const dyn::Coordinates zero = dyn::Coordinates::Zero(m.coordinate_count);
      finite = finite && dyn::rnea(m, q, zero, zero, {}).allFinite();
    }
  } else {
    const auto& serial = std::get<mla::kin::SerialArmModel>(model);
    finite = mla::kin::serial_forward_kinematics(serial, serial.home).matrix().allFinite();
    if (serial.links) {
      const dyn::Multibody m = dyn::serial_multibody(serial);
      const dyn::Coordinates zero = dyn::Coordinates::Zero(m.coordinate_count);
      finite = finite && dyn::rnea(m, serial.home, zero, zero, {}).allFinite();
    }
  }
  if (!finite) __builtin_trap();  // an accepted arm must have finite kinematics and torques
  return 0;
}
