// svm_classifier.h — a C-SVC with an RBF kernel (libsvm) that ranks grasp attempts.
//
// Training scales the features (feature_scaling.h, fitted on the training set only) and
// weights each class by N / (2·n_class), as the paper's authors did against class imbalance,
// so that C applies to both classes with equal total weight. The trained model keeps its
// scaling, its support vectors and their coefficients; it no longer depends on libsvm's memory.
//
// The decision value ranks attempts: the larger, the more likely a success. It is
// Σ coef_i·exp(−γ·|x − sv_i|²) − ρ on the scaled features, with the sign chosen so that the
// success class is positive (libsvm's own sign depends on which label it saw first). The
// predicted outcome at a threshold t is "success" when the decision value is > t; libsvm's own
// prediction is t = 0.
//
// Deterministic: libsvm's C-SVC training has no randomness, and the same set and parameters
// give bit-identical models. Thread safety: training and prediction touch no shared state, so
// separate calls may run in parallel; a model is immutable after training or loading.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/learning/feature_scaling.h"
#include "core/learning/labelled_set.h"

namespace graspd {

struct SvmParams {
  double c = 1.0;               // the soft-margin penalty C (> 0)
  double gamma = 0.1;           // RBF width γ (> 0), on features scaled to [−1, 1]
  bool balance_classes = true;  // weight each class by N / (2·n_class)
  double tolerance = 1e-3;      // libsvm's stopping tolerance (eps)
  double cache_mb = 40.0;       // libsvm's kernel cache
};

struct SvmModel {
  SvmParams params;
  FeatureScaling scaling;
  Eigen::MatrixXd support_vectors;  // dim × n_sv, scaled
  Eigen::VectorXd coefficients;     // n_sv values: y_i·α_i, success positive
  double rho = 0.0;

  [[nodiscard]] Eigen::Index dim() const { return scaling.dim(); }
  // One decision value per column of `features` (dim × n, unscaled). Throws
  // std::invalid_argument on a dimension mismatch or a non-finite feature.
  [[nodiscard]] Eigen::VectorXd decision_values(const Eigen::MatrixXf& features) const;
};

// Throws std::invalid_argument on an empty set, a set with one class only, non-finite
// features or parameters libsvm refuses (its message is passed on).
SvmModel train_svm(const LabelledSet& set, const SvmParams& params);

// A training set's RBF kernel for one γ, computed once for trainings at several C (the grid
// search's cells of one γ and fold): every value as libsvm computes it, in the same order of
// operations, handed to libsvm as a precomputed kernel, so that train() gives bit for bit the
// model train_svm(set, params) gives, without computing a kernel value again. Memory: about
// 16·n² bytes for n attempts. Immutable after construction: trainings on it may run in parallel.
class RbfKernel {
 public:
  // Throws what train_svm throws for the set, and std::invalid_argument for a γ ≤ 0.
  RbfKernel(const LabelledSet& set, double gamma);
  ~RbfKernel();
  RbfKernel(const RbfKernel&) = delete;
  RbfKernel& operator=(const RbfKernel&) = delete;

  // params.gamma must be the kernel's (std::invalid_argument otherwise).
  [[nodiscard]] SvmModel train(const SvmParams& params) const;
  [[nodiscard]] double gamma() const { return gamma_; }

 private:
  struct Rows;  // libsvm's rows of the kernel
  double gamma_;
  FeatureScaling scaling_;
  Eigen::MatrixXd scaled_;  // dim × n
  std::vector<std::uint8_t> labels_;
  std::size_t successes_ = 0;
  Rows* rows_;
};

// The decision values libsvm itself computes for the same model (svm_predict_values), for
// checking that decision_values() agrees with it.
Eigen::VectorXd libsvm_decision_values(const LabelledSet& training, const SvmParams& params,
                                       const Eigen::MatrixXf& features);

// A text form that loads back bit for bit (numbers as hexadecimal floating point).
std::string serialize_svm_model(const SvmModel& model);
// Throws std::invalid_argument naming the first thing wrong with the text.
SvmModel parse_svm_model(std::string_view text);

}  // namespace graspd
