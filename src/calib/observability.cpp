#include "mla/calib/observability.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mla::calib {

namespace {

// The indices of the singular values s (descending, size p; the missing ones of a J with fewer
// rows than columns are 0).
// `relative_floor`: a singular value below relative_floor * s_1 is round-off of a rank
// deficiency (the SVD resolves ~1e-15 s_1; the eigenvalues of J^T J only ~1e-16 s_1^2, i.e.
// sqrt of that on s).
Observability from_singular_values(const Eigen::VectorXd& s, int pose_count,
                                   double relative_floor) {
  Observability o;
  const Eigen::Index p = s.size();
  const double s1 = s[0];
  const double sp = s[p - 1];
  const double floor = s1 * relative_floor;
  if (!(s1 > 0.0) || !(sp > floor)) return o;
  // Geometric mean through logarithms: the product of 36 values over- or underflows easily.
  const double log_mean = s.array().log().sum() / static_cast<double>(p);
  o.o1 = std::exp(log_mean) / std::sqrt(static_cast<double>(pose_count));
  o.o2 = sp / s1;
  o.o3 = sp;
  o.o4 = sp * sp / s1;
  return o;
}

}  // namespace

Observability observability(const Eigen::MatrixXd& J, int pose_count) {
  if (J.rows() == 0 || J.cols() == 0) {
    throw std::invalid_argument("observability: scaled_jacobian is empty (" +
                                std::to_string(J.rows()) + " x " + std::to_string(J.cols()) + ")");
  }
  if (pose_count < 1) {
    throw std::invalid_argument("observability: pose_count = " + std::to_string(pose_count) +
                                ": must be >= 1");
  }
  for (Eigen::Index c = 0; c < J.cols(); ++c) {
    for (Eigen::Index r = 0; r < J.rows(); ++r) {
      if (!std::isfinite(J(r, c))) {
        throw std::invalid_argument("observability: scaled_jacobian(" + std::to_string(r) + ", " +
                                    std::to_string(c) + ") is not finite");
      }
    }
  }
  const Eigen::Index p = J.cols();
  Eigen::VectorXd s = Eigen::VectorXd::Zero(p);
  // Jacobi, not the divide-and-conquer BDCSVD: as accurate for these sizes (tens of columns),
  // and BDCSVD cost a minute of compile time under the sanitizers.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  s.head(svd.singularValues().size()) = svd.singularValues();
  return from_singular_values(s, pose_count, static_cast<double>(p) * 1e-15);
}

Observability observability_from_information(const Eigen::MatrixXd& M, int pose_count) {
  if (M.rows() == 0 || M.rows() != M.cols()) {
    throw std::invalid_argument("observability_from_information: information is " +
                                std::to_string(M.rows()) + " x " + std::to_string(M.cols()) +
                                ": must be square and non-empty");
  }
  if (pose_count < 1) {
    throw std::invalid_argument("observability_from_information: pose_count = " +
                                std::to_string(pose_count) + ": must be >= 1");
  }
  if (!M.allFinite())
    throw std::invalid_argument("observability_from_information: information is not finite");
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M, Eigen::EigenvaluesOnly);
  // Ascending eigenvalues -> descending singular values.
  Eigen::VectorXd s = eig.eigenvalues().reverse().cwiseMax(0.0).cwiseSqrt();
  return from_singular_values(s, pose_count, std::sqrt(static_cast<double>(M.rows()) * 1e-15));
}

}  // namespace mla::calib
