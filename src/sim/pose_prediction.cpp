#include "mla/sim/pose_prediction.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mla/predict/model_file.hpp"
#include "mla/predict/series.hpp"
#include "mla/predict/training.hpp"
#include "mla/sea/synthesis.hpp"
#include "mla/sim/manifold_motion.hpp"

namespace mla::sim {

PosePrediction::PosePrediction(std::unique_ptr<predict::Predictor> predictor)
    : predictor_(std::move(predictor)) {
  if (!predictor_) throw std::invalid_argument("PosePrediction: no predictor");
  const predict::PredictorShape& shape = predictor_->shape();
  tn_s_ = shape.tn_s;
  inputs_ = shape.input_samples;
  horizon_ = shape.horizon_steps;
  history_.assign(static_cast<std::size_t>(inputs_), PoseVector{});
  history_matrix_.resize(6, inputs_);
  prediction_.resize(6, horizon_);
}

void PosePrediction::observe(double t, const PoseVector& pose) {
  if (!started_) {
    started_ = true;
    next_grid_s_ = t;
  }
  // Grid instants passed since the last measurement take the latest measurement before them.
  while (t >= next_grid_s_ - 1e-9) {
    history_[head_] = t > next_grid_s_ + 1e-9 ? latest_ : pose;
    head_ = (head_ + 1) % history_.size();
    count_ = std::min(count_ + 1, history_.size());
    last_grid_s_ = next_grid_s_;
    next_grid_s_ += tn_s_;
  }
  latest_ = pose;
}

bool PosePrediction::ready() const noexcept { return count_ == history_.size(); }

bool PosePrediction::predict(std::span<const double> at_s, std::vector<PoseVector>& out) {
  if (!ready()) return false;
  for (int c = 0; c < inputs_; ++c) {  // oldest first
    const PoseVector& p = history_[(head_ + static_cast<std::size_t>(c)) % history_.size()];
    for (int d = 0; d < 6; ++d) history_matrix_(d, c) = p[d];
  }
  if (!predictor_->predict(history_matrix_, prediction_)) return false;
  out.resize(at_s.size());
  for (std::size_t i = 0; i < at_s.size(); ++i) {
    // Step position of the query: 0 is the last grid sample, j the prediction P_{k+j|k}.
    const double x = std::clamp((at_s[i] - last_grid_s_) / tn_s_, 0.0, double(horizon_));
    const int j0 = std::min(static_cast<int>(std::floor(x)), horizon_ - 1);
    const double w = x - j0;
    for (int d = 0; d < 6; ++d) {
      const double a = j0 == 0 ? history_matrix_(d, inputs_ - 1) : prediction_(d, j0 - 1);
      const double b = prediction_(d, j0);
      out[i][d] = a + w * (b - a);
    }
  }
  return true;
}

namespace {

std::unique_ptr<predict::Predictor> train_on(const predict::MotionSeries& series,
                                             predict::PredictorKind kind,
                                             const predict::PredictorShape& shape) {
  switch (kind) {
    case predict::PredictorKind::Persistence:
      return std::make_unique<predict::PersistencePredictor>(shape);
    case predict::PredictorKind::Linear:
    case predict::PredictorKind::LinearDof:
      return predict::train_linear(kind, series, shape, predict::LinearTrainingOptions{});
    case predict::PredictorKind::Ann1:
    case predict::PredictorKind::Ann6:
      return predict::train_ann(kind, series, shape, predict::AnnTrainingOptions{});
    default:
      throw std::invalid_argument(std::string("predictor '") + predict::to_string(kind) +
                                  "' cannot be trained on a motion record here");
  }
}

// The training series as the predictor will see its inputs: with the measurement noise.
predict::MotionSeries with_noise(const predict::MotionSeries& series, double sigma,
                                 std::uint64_t seed) {
  if (!(sigma > 0.0)) return series;
  return predict::add_noise(series, predict::Vector6::Constant(sigma), seed ^ 0x7ea1ULL);
}

}  // namespace

std::unique_ptr<predict::Predictor> train_scene_predictor(const sea::Scene& scene,
                                                          predict::PredictorKind kind,
                                                          const predict::PredictorShape& shape,
                                                          double duration_s, std::uint64_t seed,
                                                          double noise_sigma) {
  shape.validate();
  if (kind == predict::PredictorKind::Persistence) {
    return std::make_unique<predict::PersistencePredictor>(shape);
  }
  sea::SynthesisOptions options;
  options.duration_s = duration_s;
  options.dt_s = std::min(0.1, shape.tn_s / 4.0);
  options.reference_poses = false;
  const sea::MotionRecord record = sea::synthesize_record(scene, options, seed);
  const predict::MotionSeries series = predict::from_record(record, shape.tn_s);
  return train_on(with_noise(series, noise_sigma, seed), kind, shape);
}


std::unique_ptr<predict::Predictor> train_motion_predictor(const ManifoldMotion& motion,
                                                           predict::PredictorKind kind,
                                                           const predict::PredictorShape& shape,
                                                           double duration_s,
                                                           double noise_sigma) {
  shape.validate();
  const Eigen::Index n = static_cast<Eigen::Index>(duration_s / shape.tn_s);
  predict::MotionSeries series;
  series.dt_s = shape.tn_s;
  series.t0_s = 1e5;
  series.values.resize(6, n);
  series.source = "motion source from t = 1e5 s";
  for (Eigen::Index i = 0; i < n; ++i) {
    const ManifoldSample m = motion.at(series.t0_s + static_cast<double>(i) * shape.tn_s);
    double roll, pitch, yaw;
    sea::zyx_angles(m.X_0m.linear(), roll, pitch, yaw);
    const Eigen::Vector3d p = m.X_0m.translation();
    series.values.col(i) << p.x(), p.y(), p.z(), roll, pitch, yaw;
  }
  return train_on(with_noise(series, noise_sigma, 1), kind, shape);
}

std::unique_ptr<predict::Predictor> simulation_predictor(const std::string& model_file,
                                                         const std::string& kind_name,
                                                         double length_scale,
                                                         const sea::Scene* scene,
                                                         const ManifoldMotion& motion,
                                                         std::uint64_t seed,
                                                         double noise_sigma) {
  if (!model_file.empty()) return predict::load_model(model_file);
  predict::PredictorShape shape;
  shape.tn_s = 0.8 * std::sqrt(length_scale);
  const predict::PredictorKind kind = predict::predictor_kind_from_string(kind_name);
  const double training_s = 126.0 * 60.0 * std::sqrt(length_scale);  // the thesis' 126 min
  if (kind == predict::PredictorKind::Persistence) {
    return std::make_unique<predict::PersistencePredictor>(shape);
  }
  if (scene) return train_scene_predictor(*scene, kind, shape, training_s, seed + 1000, noise_sigma);
  return train_motion_predictor(motion, kind, shape, training_s, noise_sigma);
}

}  // namespace mla::sim
