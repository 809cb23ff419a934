// Building the models: the arms' multibody trees from their arm files, and the errors of a model
// that cannot be simulated (each names the file or the body and the constraint).
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "test_util.hpp"

namespace mla::dyn {
namespace {

void expect_invalid(const Multibody& m, std::initializer_list<std::string> fragments) {
  try {
    m.validate();
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const auto& f : fragments) {
      EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
    }
  }
}

TEST(DynModel, ArmsBuildFromTheirFiles) {
  const Multibody dcma = test::arm_model("dcma");
  EXPECT_EQ(dcma.coordinate_count, kLoadingArmCoordinates);
  EXPECT_EQ(dcma.body_count, 7);  // the counterweights joined to the inboard link and the crank
  EXPECT_EQ(dcma.free_count(), 1);
  EXPECT_TRUE(dcma.free[kThetaDeck]);
  // About 100 t (the thesis' DCMA), the OLAF at 1/4 scale (masses / 64).
  EXPECT_NEAR(dcma.total_mass_kg(), 100e3, 10e3);
  EXPECT_NEAR(test::arm_model("olaf").total_mass_kg(), dcma.total_mass_kg() / 64.0,
              0.05 * dcma.total_mass_kg() / 64.0);
  const Multibody iiwa = test::arm_model("iiwa");
  EXPECT_EQ(iiwa.coordinate_count, 7);
  EXPECT_EQ(iiwa.free_count(), 0);
  EXPECT_NEAR(iiwa.total_mass_kg(), 17.5, 1e-12);
}

TEST(DynModel, ArmsWithoutInertialDataAreRefused) {
  kin::ArmModel arm = kin::load_builtin_loading_arm("olaf");
  arm.inertia.reset();
  arm.source = "my_arm.yaml";
  try {
    (void)loading_arm_multibody(arm);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("my_arm.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("inertial data"), std::string::npos) << e.what();
  }
  kin::SerialArmModel serial = kin::load_builtin_serial_arm("iiwa");
  serial.links.reset();
  serial.source = "my_robot.yaml";
  try {
    (void)serial_multibody(serial);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("my_robot.yaml"), std::string::npos) << e.what();
  }
  // An invalid body in code (the arm file's checks bypassed) is refused by the model.
  kin::ArmModel bad = kin::load_builtin_loading_arm("olaf");
  bad.source = "bad.yaml";
  bad.inertia->rod.mass_kg = -1.0;
  try {
    (void)loading_arm_multibody(bad);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rod"), std::string::npos) << e.what();
  }
}

TEST(DynModel, InvalidModelsNameTheBodyAndTheConstraint) {
  const Multibody good = test::arm_model("olaf");
  EXPECT_NO_THROW(good.validate());
  Multibody m = good;
  m.coordinate_count = 0;
  expect_invalid(m, {"coordinate_count"});
  m = good;
  m.coordinate_count = kMaxCoordinates + 1;
  expect_invalid(m, {"coordinate_count"});
  m = good;
  m.body_count = kMaxBodies + 1;
  expect_invalid(m, {"body_count"});
  m = good;
  m.bodies[3].parent = 3;
  expect_invalid(m, {"bodies[3]", "style80", "parent"});
  m = good;
  m.bodies[2].joint.d_m = std::nan("");
  expect_invalid(m, {"bodies[2]", "finite"});
  m = good;
  m.bodies[1].coupling[0] = std::numeric_limits<double>::infinity();
  expect_invalid(m, {"bodies[1]", "coupling[0]"});
  m = good;
  m.bodies[1].coupling[6] = 1.0;  // beyond the coordinates
  expect_invalid(m, {"bodies[1]", "coupling[6]"});
  m = good;
  m.bodies[4].coupling[kGamma] = 0.0;  // gamma moves nothing
  expect_invalid(m, {"coordinate 4", "gamma", "moves no body"});
  m = good;
  m.bodies[0].inertia.inertia_com_kgm2(2, 2) = 100.0;  // triangle inequality
  expect_invalid(m, {"bodies[0]", "turntable", "inertia_kgm2"});
  m = good;
  m.free_damping_nms_rad[kThetaDeck] = -1.0;
  expect_invalid(m, {"free_damping_nms_rad[3]"});
  m = good;
  m.tool_body = 9;
  expect_invalid(m, {"tool_body"});
  m = good;
  for (int i = 0; i < m.body_count; ++i) m.bodies[static_cast<std::size_t>(i)].inertia = {};
  expect_invalid(m, {"no mass"});
}

}  // namespace
}  // namespace mla::dyn
