// Benchmarks of the prediction path: one evaluation of the six-dimension network
// (600 -> 10 -> 6, eq. 5.13) <= 1 us; a full 5-step closed-loop prediction <= 5 us.
// Weights are random: the cost does not depend on their values.
#include <benchmark/benchmark.h>

#include "mla/predict/predictor.hpp"
#include "mla/predict/training.hpp"

namespace {

namespace mp = mla::predict;

const mp::PredictorShape kShape{mp::kThesisTnS, mp::kThesisInputs, mp::kThesisHorizon};

mp::Normalization norm() {
  mp::Normalization n;
  n.mean << 0.0, -10.0, -6.0, 0.0, 0.0, 0.0;
  n.scale << 0.05, 0.9, 0.6, 0.03, 0.005, 0.001;
  return n;
}

mp::Matrix6X history() { return mp::Matrix6X::Random(6, mp::kThesisInputs); }

void BM_Ann6Evaluate(benchmark::State& state) {
  mp::AnnPredictor p(mp::PredictorKind::Ann6, kShape, norm(),
                     {mp::random_network(600, 10, 6, 1)});
  const Eigen::VectorXd x = Eigen::VectorXd::Random(600);
  Eigen::VectorXd y(6);
  for (auto _ : state) {
    p.evaluate(0, x, y);
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Ann6Evaluate);

void run_predict(benchmark::State& state, mp::Predictor& p) {
  const mp::Matrix6X h = history();
  mp::Matrix6X out(6, mp::kThesisHorizon);
  for (auto _ : state) {
    const bool ok = p.predict(h, out);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}

void BM_Ann6Predict5(benchmark::State& state) {
  mp::AnnPredictor p(mp::PredictorKind::Ann6, kShape, norm(),
                     {mp::random_network(600, 10, 6, 1)});
  run_predict(state, p);
}
BENCHMARK(BM_Ann6Predict5);

void BM_Ann1Predict5(benchmark::State& state) {
  std::vector<mp::Network> nets;
  for (int d = 0; d < 6; ++d) nets.push_back(mp::random_network(100, 5, 1, d));
  mp::AnnPredictor p(mp::PredictorKind::Ann1, kShape, norm(), nets);
  run_predict(state, p);
}
BENCHMARK(BM_Ann1Predict5);

void BM_LinearPredict5(benchmark::State& state) {
  mp::LinearPredictor p(mp::PredictorKind::Linear, kShape, norm(),
                        {Eigen::MatrixXd::Random(30, 601)});
  run_predict(state, p);
}
BENCHMARK(BM_LinearPredict5);

void BM_LinearDofPredict5(benchmark::State& state) {
  mp::LinearPredictor p(mp::PredictorKind::LinearDof, kShape, norm(),
                        std::vector<Eigen::MatrixXd>(6, Eigen::MatrixXd::Random(5, 101)));
  run_predict(state, p);
}
BENCHMARK(BM_LinearDofPredict5);

void BM_PersistencePredict5(benchmark::State& state) {
  mp::PersistencePredictor p(kShape);
  run_predict(state, p);
}
BENCHMARK(BM_PersistencePredict5);

}  // namespace
