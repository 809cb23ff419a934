#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "mla/predict/floor.hpp"
#include "mla/predict/model_file.hpp"
#include "mla/predict/training.hpp"
#include "test_support.hpp"

namespace mla::predict {
namespace {

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string load_error(const std::filesystem::path& p, int expected = 0) {
  try {
    (void)load_model(p, expected);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

std::vector<std::unique_ptr<Predictor>> all_kinds() {
  const MotionSeries s = test::small_record();
  const PredictorShape sh{0.8, 10, 4};
  std::vector<std::unique_ptr<Predictor>> ps;
  ps.push_back(std::make_unique<PersistencePredictor>(sh));
  ps.push_back(train_linear(PredictorKind::Linear, s, sh, {}));
  ps.push_back(train_linear(PredictorKind::LinearDof, s, sh, {}));
  AnnTrainingOptions o;
  o.hidden = 3;
  o.restarts = 1;
  o.max_iterations = 5;
  ps.push_back(train_ann(PredictorKind::Ann1, s, sh, o));
  ps.push_back(train_ann(PredictorKind::Ann6, s, sh, o));
  FloorOptions fo;
  fo.shape = sh;
  sea::Scene scene = sea::reference_scene();
  ps.push_back(std::move(optimal_linear_floor(scene, fo, Normalization::of(s).mean).predictor));
  return ps;
}

TEST(ModelFile, RoundTripGivesIdenticalPredictions) {
  const auto dir = test::scratch_dir("model");
  const MotionSeries s = test::small_record();
  for (auto& p : all_kinds()) {
    const auto path = dir / (std::string(to_string(p->kind())) + ".json");
    save_model(*p, path);
    auto q = load_model(path, 10);
    ASSERT_EQ(q->kind(), p->kind());
    EXPECT_EQ(q->shape().tn_s, p->shape().tn_s);
    EXPECT_EQ(q->shape().horizon_steps, 4);
    EXPECT_EQ(q->normalization().mean, p->normalization().mean);
    EXPECT_EQ(q->training().trainer, p->training().trainer);
    EXPECT_EQ(q->training().samples, p->training().samples);
    Matrix6X a(6, 4), b(6, 4);
    for (Eigen::Index k = 9; k < s.size() - 4; k += 101) {
      ASSERT_TRUE(p->predict(s.values.middleCols(k - 9, 10), a));
      ASSERT_TRUE(q->predict(s.values.middleCols(k - 9, 10), b));
      EXPECT_EQ(a, b) << to_string(p->kind());  // 17 significant digits: bit-exact
    }
  }
}

TEST(ModelFile, RejectsOtherVersionsSizesAndCorruptFiles) {
  const auto dir = test::scratch_dir("model");
  auto ps = all_kinds();
  const auto good = dir / "good.json";
  save_model(*ps[4], good);  // ann6
  const std::string text = read_all(good);

  EXPECT_NE(load_error(good, 100).find("input size N_i = 10, expected 100"), std::string::npos);

  auto variant = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string t = text;
    const auto pos = t.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    t.replace(pos, from.size(), to);
    const auto p = dir / name;
    std::ofstream(p) << t;
    return load_error(p);
  };
  std::string e = variant("v2.json", "\"version\": 1", "\"version\": 2");
  EXPECT_NE(e.find("v2.json"), std::string::npos) << e;
  EXPECT_NE(e.find("version 2 is not supported"), std::string::npos) << e;
  e = variant("ni.json", "\"input_samples\": 10", "\"input_samples\": 11");
  EXPECT_NE(e.find("expected"), std::string::npos) << e;
  e = variant("fmt.json", "mla-predict-model", "something-else");
  EXPECT_NE(e.find("not a predictor model"), std::string::npos) << e;
  e = variant("kind.json", "\"predictor\": \"ann6\"", "\"predictor\": \"ann7\"");
  EXPECT_NE(e.find("ann7"), std::string::npos) << e;
  e = variant("scale.json", "\"scale\": [", "\"scale\": [-1.0, ");
  EXPECT_FALSE(e.empty());

  const auto cut = dir / "cut.json";
  std::ofstream(cut) << text.substr(0, text.size() / 2);
  e = load_error(cut);
  EXPECT_NE(e.find("cut.json"), std::string::npos) << e;
  EXPECT_NE(e.find("not valid JSON"), std::string::npos) << e;
  EXPECT_NE(load_error(dir / "missing.json").find("no such file"), std::string::npos);
}

}  // namespace
}  // namespace mla::predict
