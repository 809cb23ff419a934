// Inputs of extreme magnitude never give a non-finite result reported as a success: model
// files are read strictly with bounded magnitudes, the evaluation refuses non-finite errors,
// and sampling times that would not fit in memory are refused with their size.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "mla/core/files.hpp"
#include "mla/predict/evaluation.hpp"
#include "mla/predict/floor.hpp"
#include "mla/predict/model_file.hpp"
#include "mla/predict/training.hpp"
#include "test_support.hpp"

namespace mla::predict {
namespace {

nlohmann::json model_json() {
  const auto dir = test::scratch_dir("inputs");
  const auto p = train_linear(PredictorKind::Linear, test::small_record(), {0.8, 10, 4}, {});
  save_model(*p, dir / "linear.json");
  return nlohmann::json::parse(core::read_text_file(dir / "linear.json"));
}

std::string parse_error(const std::string& text) {
  try {
    (void)parse_model(text, "m.json");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(PredictInputs, ModelFilesOfExtremeMagnitudeAreRefused) {
  const nlohmann::json good = model_json();
  EXPECT_EQ(parse_error(good.dump()), "");
  // The normalization mean (1e308 gave null metrics), a weight, T_n (1e-300 gave bad_alloc).
  nlohmann::json j = good;
  j["normalization"]["mean"][1] = 1e308;
  EXPECT_NE(parse_error(j.dump()).find("'normalization.mean'[1] = 1e+308 is beyond +-10000"),
            std::string::npos)
      << parse_error(j.dump());
  j = good;
  j["linear_weights"][0]["data"][3] = -1e308;
  EXPECT_NE(parse_error(j.dump()).find("data'[3] = -1e+308 is beyond +-1e+09"), std::string::npos)
      << parse_error(j.dump());
  j = good;
  j["tn_s"] = 1e-300;
  EXPECT_NE(parse_error(j.dump()).find("'tn_s' = 1e-300 is out of range"), std::string::npos)
      << parse_error(j.dump());
  std::string dup = good.dump();
  dup.replace(dup.find("\"tn_s\":0.8"), 10, "\"tn_s\":0.8,\"tn_s\":0.4");
  EXPECT_NE(parse_error(dup).find("key 'tn_s' is given twice"), std::string::npos)
      << parse_error(dup);
  // In range: loads.
  j = good;
  j["normalization"]["mean"][1] = -9999.0;
  EXPECT_EQ(parse_error(j.dump()), "");
  try {
    (void)load_model(test::scratch_dir("inputs"));
    ADD_FAILURE() << "a folder was read as a model";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
  }
}

// A predictor whose predictions overflow: the evaluation throws, it never reports null.
TEST(PredictInputs, NonFiniteErrorsAreAnErrorNotAResult) {
  const MotionSeries s = test::small_record();
  const PredictorShape sh{0.8, 10, 4};
  auto p = train_linear(PredictorKind::Linear, s, sh, {});
  std::vector<Eigen::MatrixXd> w = p->weights();
  w[0](0, 0) = 1e300;
  LinearPredictor big(PredictorKind::Linear, sh, p->normalization(), std::move(w));
  MotionSeries extreme = s;
  extreme.values(0, 20) = 1e200;
  try {
    (void)evaluate(big, extreme, extreme);
    ADD_FAILURE() << "non-finite metrics reported";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
}

TEST(PredictInputs, ShapesAndSamplingAreBounded) {
  PredictorShape sh;
  sh.tn_s = 1e-300;
  EXPECT_THROW(sh.validate(), std::invalid_argument);
  const std::vector<double> t = {0.0, 1e6};
  Matrix6X v = Matrix6X::Zero(6, 2);
  try {
    (void)resample(t, v, 1e-3);  // 1e9 samples
    ADD_FAILURE() << "1e9 samples accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("samples, more than 1e+08"), std::string::npos)
        << e.what();
  }
  AnnTrainingOptions o;
  o.max_iterations = 2000000000;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace mla::predict
