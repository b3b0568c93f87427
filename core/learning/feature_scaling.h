// feature_scaling.h — per-feature affine scaling to [−1, 1], fitted on training data only.
//
// As libsvm's svm-scale: each feature's training minimum maps to −1 and its maximum to +1. A
// feature that is constant in training maps to 0 everywhere (it carries no information there).
// Test data is scaled with the training fit, so its values may fall outside [−1, 1].
#pragma once

#include <Eigen/Core>

namespace graspd {

struct FeatureScaling {
  Eigen::VectorXd minimum;  // per feature, of the training data
  Eigen::VectorXd maximum;
  [[nodiscard]] Eigen::Index dim() const { return minimum.size(); }
  // Scaled copy of `features` (dim × n). Throws std::invalid_argument on a dimension mismatch.
  [[nodiscard]] Eigen::MatrixXd apply(const Eigen::MatrixXf& features) const;
};

// Throws std::invalid_argument on an empty matrix or non-finite values.
FeatureScaling fit_feature_scaling(const Eigen::MatrixXf& features);

}  // namespace graspd
