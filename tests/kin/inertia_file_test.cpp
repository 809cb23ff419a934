// The arm files' inertial data (links, counterweights, parallelogram): every bad value is an
// error naming the file, the line and the key; the built-in arms' bodies are the numbers of their
// YAML (read here by yaml-cpp directly, not by the arm-file parser).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "mla/kin/arm_file.hpp"

namespace mla::kin {
namespace {

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(s.find(from, at + 1), std::string::npos) << "not unique: " << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// The 1-based line of the first occurrence of `fragment` in `text`.
int line_of(const std::string& text, const std::string& fragment) {
  const auto at = text.find(fragment);
  EXPECT_NE(at, std::string::npos) << fragment;
  int line = 1;
  for (std::size_t i = 0; i < at && i < text.size(); ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

// Parses `text` as test.yaml and expects an error holding "test.yaml:<line>" and every fragment.
void expect_error(const std::string& text, int line, std::initializer_list<std::string> fragments) {
  try {
    (void)parse_arm(text, "test.yaml");
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    const std::string where = "test.yaml:" + std::to_string(line) + ":";
    EXPECT_NE(msg.find(where), std::string::npos) << "'" << where << "' not in: " << msg;
    for (const auto& f : fragments) {
      EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
    }
  }
}

const std::string kInboard =
    "{name: inboard, mass_kg: 14000, com_m: [5.0, 0, 0], inertia_kgm2: [2520, 116700, 116700, 0, "
    "0, 0]}";

// A bad value in the DCMA's inboard link (links[1]).
void expect_inboard_error(const std::string& bad_entry,
                          std::initializer_list<std::string> fragments) {
  const std::string dcma(builtin_arm_yaml("dcma"));
  const std::string text = replace(dcma, kInboard, bad_entry);
  expect_error(text, line_of(dcma, kInboard), fragments);
}

TEST(InertiaFile, BadBodiesNameFileLineAndKey) {
  expect_inboard_error(
      "{name: inboard, mass_kg: -1, com_m: [5.0, 0, 0], inertia_kgm2: [2520, 116700, 116700, 0, 0, "
      "0]}",
      {"links[1]", "mass_kg", "-1"});
  expect_inboard_error(
      "{name: inboard, mass_kg: .nan, com_m: [5.0, 0, 0], inertia_kgm2: [2520, 116700, 116700, 0, "
      "0, 0]}",
      {"links[1]", "mass_kg"});
  expect_inboard_error(
      "{name: inboard, mass_kg: 14000, com_m: [nan, 0, 0], inertia_kgm2: [2520, 116700, 116700, 0, "
      "0, 0]}",
      {"links[1]", "com_m"});
  expect_inboard_error(
      "{name: inboard, mass_kg: 14000, com_m: [5.0, 0, 0], inertia_kgm2: [2520, 116700, .inf, 0, "
      "0, 0]}",
      {"links[1]", "inertia_kgm2"});
  // Indefinite: ixy larger than the geometric mean of ixx and iyy.
  expect_inboard_error(
      "{name: inboard, mass_kg: 14000, com_m: [5.0, 0, 0], inertia_kgm2: [2520, 116700, 116700, "
      "60000, 0, 0]}",
      {"links[1]", "inertia_kgm2", "not positive definite"});
  // Positive definite but no rigid body: I1 + I2 < I3.
  expect_inboard_error(
      "{name: inboard, mass_kg: 14000, com_m: [5.0, 0, 0], inertia_kgm2: [100, 200, 1000, 0, 0, "
      "0]}",
      {"links[1]", "inertia_kgm2", "triangle inequality"});
  // An inertia without mass.
  expect_inboard_error(
      "{name: inboard, mass_kg: 0, com_m: [5.0, 0, 0], inertia_kgm2: [2520, 116700, 116700, 0, 0, "
      "0]}",
      {"links[1]", "inertia_kgm2"});
  expect_inboard_error(
      "{name: inboard, mass_kg: 14000, com_m: [5.0, 0], inertia_kgm2: [2520, 116700, 116700, 0, 0, "
      "0]}",
      {"links[1]", "com_m"});
  expect_inboard_error(
      "{name: inboard, mass_kg: 14000, com_m: [5.0, 0, 0], inertia_kgm2: [2520, 116700, 116700]}",
      {"links[1]", "inertia_kgm2"});
  expect_inboard_error(
      "{name: inboard, mass_kg: 14000, mass_kg: 14000, com_m: [5.0, 0, 0], inertia_kgm2: [2520, "
      "116700, 116700, 0, 0, 0]}",
      {"mass_kg", "appears twice"});
  expect_inboard_error(
      "{name: inboard, mass: 14000, com_m: [5.0, 0, 0], inertia_kgm2: [2520, 116700, 116700, 0, 0, "
      "0]}",
      {"links[1]", "mass"});
  expect_inboard_error(
      "{name: inboard, com_m: [5.0, 0, 0], inertia_kgm2: [2520, 116700, 116700, 0, 0, 0]}",
      {"links[1]", "mass_kg"});
  expect_inboard_error("[14000, 5.0]", {"links[1]"});
}

TEST(InertiaFile, BadListsAndMissingPartsNameFileLineAndKey) {
  const std::string dcma(builtin_arm_yaml("dcma"));
  // A wrong `links:` length (4 bodies for 5 DH rows).
  const std::string swivel =
      "  - {name: swivel and coupler, mass_kg: 5000, com_m: [0, 0, 0.5], inertia_kgm2: [12000, "
      "12000, 4800, 0, 0, 0]}\n";
  expect_error(replace(dcma, swivel, ""), line_of(dcma, "links:"), {"links", "5"});
  // Inertial data without the parallelogram.
  const auto pg_at = dcma.find("parallelogram:");
  const auto pg_end = dcma.find("style80_damping_nms_rad");
  ASSERT_NE(pg_at, std::string::npos);
  ASSERT_NE(pg_end, std::string::npos);
  const std::string no_pg = dcma.substr(0, pg_at) + dcma.substr(pg_end);
  // (at the line of a part that is there)
  expect_error(no_pg, line_of(dcma, "counterweights:"), {"parallelogram", "missing"});
  // A counterweight with a negative mass; a negative crank; a duplicate counterweight; an unknown
  // parallelogram key; a negative damping.
  const std::string cw_in = "inboard: {mass_kg: 36000,";
  expect_error(replace(dcma, cw_in, "inboard: {mass_kg: -36000,"), line_of(dcma, cw_in),
               {"counterweights.inboard", "mass_kg"});
  expect_error(replace(dcma, "crank_length_m: 3.0", "crank_length_m: -3.0"),
               line_of(dcma, "crank_length_m: 3.0"), {"crank_length_m"});
  const std::string rod = "  rod: {mass_kg: 1500,";
  expect_error(replace(dcma, rod, "  rods: {mass_kg: 1500,"), line_of(dcma, rod), {"rods"});
  expect_error(
      replace(dcma, "  crank_length_m: 3.0\n", "  crank_length_m: 3.0\n  crank_length_m: 3.0\n"),
      line_of(dcma, "crank_length_m: 3.0") + 1, {"crank_length_m", "appears twice"});
  expect_error(replace(dcma, "style80_damping_nms_rad: 3140", "style80_damping_nms_rad: -1"),
               line_of(dcma, "style80_damping_nms_rad: 3140"), {"style80_damping_nms_rad"});
  // A serial arm: 6 links for 7 rows.
  const std::string iiwa(builtin_arm_yaml("iiwa"));
  const std::string last =
      "  - {mass_kg: 0.3, com_m: [0, 0, 0.07], inertia_kgm2: [0.001, 0.001, 0.001, 0, 0, 0]}\n";
  expect_error(replace(iiwa, last, ""), line_of(iiwa, "links:"), {"links", "7"});
  // A serial arm: a triangle-inequality violation in links[6].
  expect_error(replace(iiwa, "inertia_kgm2: [0.001, 0.001, 0.001, 0, 0, 0]",
                       "inertia_kgm2: [0.001, 0.001, 0.003, 0, 0, 0]"),
               line_of(iiwa, last.substr(2)), {"links[6]", "inertia_kgm2", "triangle"});
}

// The parsed bodies are the YAML's numbers (read by yaml-cpp here), in the documented order
// [ixx, iyy, izz, ixy, ixz, iyz] and symmetric.
void expect_body(const YAML::Node& node, const BodyInertia& b, const std::string& what) {
  EXPECT_EQ(b.mass_kg, node["mass_kg"].as<double>()) << what;
  for (int k = 0; k < 3; ++k) EXPECT_EQ(b.com_m[k], node["com_m"][k].as<double>()) << what;
  const YAML::Node i = node["inertia_kgm2"];
  const Eigen::Matrix3d& I = b.inertia_com_kgm2;
  EXPECT_EQ(I(0, 0), i[0].as<double>()) << what;
  EXPECT_EQ(I(1, 1), i[1].as<double>()) << what;
  EXPECT_EQ(I(2, 2), i[2].as<double>()) << what;
  EXPECT_EQ(I(0, 1), i[3].as<double>()) << what;
  EXPECT_EQ(I(0, 2), i[4].as<double>()) << what;
  EXPECT_EQ(I(1, 2), i[5].as<double>()) << what;
  EXPECT_EQ(I, I.transpose()) << what;
}

TEST(InertiaFile, BuiltinArmsRoundTrip) {
  for (const char* name : {"dcma", "olaf"}) {
    const YAML::Node doc = YAML::Load(std::string(builtin_arm_yaml(name)));
    const ArmModel arm = load_builtin_loading_arm(name);
    ASSERT_TRUE(arm.inertia.has_value()) << name;
    const LoadingArmInertia& in = *arm.inertia;
    ASSERT_EQ(doc["links"].size(), 5U);
    for (std::size_t j = 0; j < 5; ++j) {
      expect_body(doc["links"][j], in.links[j],
                  std::string(name) + " links[" + std::to_string(j) + "]");
    }
    expect_body(doc["counterweights"]["inboard"], in.inboard_counterweight, name);
    expect_body(doc["counterweights"]["outboard"], in.outboard_counterweight, name);
    expect_body(doc["parallelogram"]["crank"], in.crank, name);
    expect_body(doc["parallelogram"]["rod"], in.rod, name);
    EXPECT_EQ(in.crank_length_m, doc["parallelogram"]["crank_length_m"].as<double>());
    EXPECT_EQ(in.style80_damping_nms_rad, doc["style80_damping_nms_rad"].as<double>());
    EXPECT_NO_THROW(in.validate());
  }
  const YAML::Node doc = YAML::Load(std::string(builtin_arm_yaml("iiwa")));
  const SerialArmModel iiwa = load_builtin_serial_arm("iiwa");
  ASSERT_TRUE(iiwa.links.has_value());
  ASSERT_EQ(doc["links"].size(), 7U);
  for (std::size_t j = 0; j < 7; ++j) {
    expect_body(doc["links"][j], (*iiwa.links)[j], "iiwa links[" + std::to_string(j) + "]");
  }
}

// Without inertial data an arm file still loads (kinematics only).
TEST(InertiaFile, InertialDataAreOptional) {
  const std::string dcma(builtin_arm_yaml("dcma"));
  const auto at = dcma.find("# Inertial data");
  ASSERT_NE(at, std::string::npos);
  const AnyArmModel m = parse_arm(dcma.substr(0, at), "test.yaml");
  ASSERT_TRUE(std::holds_alternative<ArmModel>(m));
  EXPECT_FALSE(std::get<ArmModel>(m).inertia.has_value());
  const std::string iiwa(builtin_arm_yaml("iiwa"));
  const auto at_i = iiwa.find("# Inertial data");
  ASSERT_NE(at_i, std::string::npos);
  EXPECT_FALSE(std::get<SerialArmModel>(parse_arm(iiwa.substr(0, at_i), "test.yaml")).links);
}

// BodyInertia's own checks (the models built in code use them).
TEST(InertiaFile, BodyInertiaValidation) {
  BodyInertia b;
  b.mass_kg = 2.0;
  b.inertia_com_kgm2 = BodyInertia::tensor(1, 1, 1, 0, 0, 0);
  EXPECT_NO_THROW(b.validate("body"));
  b.inertia_com_kgm2.setZero();
  EXPECT_NO_THROW(b.validate("body"));  // a point mass
  const auto expect_invalid = [](const BodyInertia& x, const std::string& fragment) {
    try {
      x.validate("the body");
      ADD_FAILURE() << "no error for " << fragment;
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("the body"), std::string::npos) << msg;
      EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
    }
  };
  BodyInertia c = b;
  c.mass_kg = -1.0;
  expect_invalid(c, "mass_kg");
  c = b;
  c.com_m.x() = std::nan("");
  expect_invalid(c, "com_m");
  c = b;
  c.inertia_com_kgm2 = BodyInertia::tensor(1, 1, 1, 0, 0, 0);
  c.inertia_com_kgm2(0, 1) = 0.5;  // asymmetric
  expect_invalid(c, "symmetric");
  c.inertia_com_kgm2 = BodyInertia::tensor(1, 1, 1, 2, 0, 0);
  expect_invalid(c, "positive definite");
  c.inertia_com_kgm2 = BodyInertia::tensor(1, 1, 3, 0, 0, 0);
  expect_invalid(c, "triangle");
  // The triangle inequality's limit (a flat plate: I1 + I2 = I3, in rotated axes) is physical.
  c.inertia_com_kgm2 = BodyInertia::tensor(1, 2, 3, 0, 0, 0);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  c.inertia_com_kgm2 = R * c.inertia_com_kgm2 * R.transpose();
  c.inertia_com_kgm2 = 0.5 * (c.inertia_com_kgm2 + c.inertia_com_kgm2.transpose()).eval();
  EXPECT_NO_THROW(c.validate("body"));
}

}  // namespace
}  // namespace mla::kin
