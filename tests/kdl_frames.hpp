// Eigen poses as KDL frames, for the tests that use KDL as the independent reference
// (tests/kin/dh_kdl_test.cpp, tests/dyn/kdl_test.cpp).
#pragma once

#include <Eigen/Geometry>
#include <kdl/frames.hpp>

namespace mla::test {

inline KDL::Frame to_kdl(const Eigen::Isometry3d& X) {
  const auto& R = X.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(X.translation().x(), X.translation().y(), X.translation().z()));
}

}  // namespace mla::test
