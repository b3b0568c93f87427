// feature_scaling.cpp — min–max scaling to [−1, 1].
#include "core/learning/feature_scaling.h"

#include <stdexcept>
#include <string>

namespace graspd {

FeatureScaling fit_feature_scaling(const Eigen::MatrixXf& features) {
  if (features.cols() == 0 || features.rows() == 0)
    throw std::invalid_argument("feature scaling: no training data");
  if (!features.allFinite()) throw std::invalid_argument("feature scaling: non-finite feature");
  const Eigen::MatrixXd values = features.cast<double>();
  return {values.rowwise().minCoeff(), values.rowwise().maxCoeff()};
}

Eigen::MatrixXd FeatureScaling::apply(const Eigen::MatrixXf& features) const {
  if (features.rows() != dim())
    throw std::invalid_argument("feature scaling: fitted on " + std::to_string(dim()) +
                                " features, given " + std::to_string(features.rows()));
  Eigen::MatrixXd scaled = features.cast<double>();
  for (Eigen::Index r = 0; r < dim(); ++r) {
    const double span = maximum[r] - minimum[r];
    if (span > 0.0)
      scaled.row(r) = ((scaled.row(r).array() - minimum[r]) * (2.0 / span) - 1.0).matrix();
    else
      scaled.row(r).setZero();
  }
  return scaled;
}

}  // namespace graspd
