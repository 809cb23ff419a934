// The prediction module in the simulations (thesis Fig. 5.21: measurement -> prediction ->
// IK -> planning): keeps the history of the measured manifold pose 0_P_m at the predictor's
// sampling time T_n and answers "where will the manifold be at time t" over the horizon
// (linear interpolation between the predicted steps P_{k+j|k}; the last one held beyond
// H T_n, which matters when the planner's horizon is longer than the predictor's).
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mla/predict/predictor.hpp"
#include "mla/sea/scene.hpp"

namespace mla::sim {

using PoseVector = std::array<double, 6>;  // x, y, z [m], roll, pitch, yaw [rad] in R_0

class PosePrediction {
 public:
  explicit PosePrediction(std::unique_ptr<predict::Predictor> predictor);

  // A measurement at time t [s] (any rate, increasing t): the samples on the T_n grid are kept
  // (the latest measurement at or before each grid instant).
  void observe(double t_s, const PoseVector& pose);
  // Enough history for the predictor (N_i samples).
  [[nodiscard]] bool ready() const noexcept;
  // Predicted poses at the times `at_s` (after the last grid sample); false when not ready.
  [[nodiscard]] bool predict(std::span<const double> at_s, std::vector<PoseVector>& out);

  [[nodiscard]] const predict::Predictor& predictor() const noexcept { return *predictor_; }

 private:
  std::unique_ptr<predict::Predictor> predictor_;
  double tn_s_;
  int inputs_, horizon_;
  std::vector<PoseVector> history_;  // ring of the last N_i grid samples
  std::size_t head_ = 0, count_ = 0;
  double next_grid_s_ = 0.0, last_grid_s_ = 0.0;
  bool started_ = false;
  PoseVector latest_{};
  predict::Matrix6X history_matrix_, prediction_;
};

// A predictor of `kind` trained for a scene (docs/sim.md): the relative manifold pose of a
// record of `duration_s` synthesized with `seed` (take another seed than the evaluation's, so
// that the prediction is judged on an independent realization of the sea), resampled at
// shape.tn_s. Persistence needs no training; linear kinds are ridge regressions; networks use
// the prediction module's default trainer (slow for ann6: minutes).
[[nodiscard]] std::unique_ptr<predict::Predictor> train_scene_predictor(
    const sea::Scene& scene, predict::PredictorKind kind, const predict::PredictorShape& shape,
    double duration_s, std::uint64_t seed, double noise_sigma = 0.0);

// `noise_sigma` (1 sigma, m and rad per DoF) is added to the training record, seeded.
// The same for any motion source (the sine experiments): the pose sampled every T_n over
// `duration_s`, starting 10^5 s later than any simulation (another stretch of the motion).
class ManifoldMotion;
[[nodiscard]] std::unique_ptr<predict::Predictor> train_motion_predictor(
    const ManifoldMotion& motion, predict::PredictorKind kind, const predict::PredictorShape& shape,
    double duration_s, double noise_sigma = 0.0);

// The predictor of a simulation: `model_file` loaded when given; else a predictor of `kind`
// (persistence, linear, linear-dof, ann1, ann6) trained on the scene (an independent record,
// seed + 1000) or, without a scene, on the motion source (train_motion_predictor), over the
// thesis' 126 min; T_n = 0.8 s and the training length Froude-scaled by `length_scale`
// (0.25 for the OLAF). `noise_sigma`: the measurement noise of the poses the predictor will be
// fed, per DoF (1 sigma, m and rad; 0: exact poses): the training record carries it too, so that
// the regression does not learn weights that amplify it (trained on exact poses, the linear
// predictor of a sea scene turned the total station's 1 mm into 0.45 m of error 3.2 s ahead).
[[nodiscard]] std::unique_ptr<predict::Predictor> simulation_predictor(
    const std::string& model_file, const std::string& kind, double length_scale,
    const sea::Scene* scene, const ManifoldMotion& motion, std::uint64_t seed,
    double noise_sigma);

}  // namespace mla::sim
