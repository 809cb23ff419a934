#pragma once

#include <cstdlib>

#include "../test_scale.hpp"
#include <filesystem>
#include <string>

#include "mla/predict/floor.hpp"

namespace mla::predict::test {

// MLA_TEST_SCALE (default 1) multiplies case counts / record lengths.
inline int test_scale() { return static_cast<int>(mla::test::scale()); }

// A scratch folder under the test's working directory (the build tree).
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto p = std::filesystem::current_path() / ("predict_test_" + name);
  std::filesystem::create_directories(p);
  return p;
}

// A 1600 s record of the reference sea from 1 rad (the linearized synthesis, 300 components,
// seed 5) about a manifold mean 10 m out and 6 m down: the model-file tests' training data.
inline MotionSeries small_record() {
  sea::Scene scene = sea::reference_scene();
  scene.sea.direction_rad = 1.0;
  Vector6 mean;
  mean << 0.0, -10.0, -6.0, 0.0, 0.0, 0.0;
  return synthesize_linearized(scene, FloorOptions{}, 1600.0, 300, 5, mean);
}

}  // namespace mla::predict::test
