// labelled_set.h — the training or test data of a grasp classifier: one feature column per
// grasp attempt, its outcome, and the group it belongs to.
//
// A group is the grasp point the attempt was made at: the attempts at the rolls of one point
// share it, so cross-validation can keep them in the same fold (group_folds.h). Labels are 1
// for a success and 0 for a failure; unfeasible attempts are not part of a labelled set.
// Features are a plain dim × n float matrix, as descriptors are (core/features/descriptor.h).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace graspd {

struct LabelledSet {
  Eigen::MatrixXf features;          // dim × n, a column per attempt
  std::vector<std::uint8_t> labels;  // n values, 1 success, 0 failure
  std::vector<std::int64_t> groups;  // n values, equal for the attempts of one grasp point
  [[nodiscard]] std::size_t size() const { return labels.size(); }
  [[nodiscard]] std::size_t dim() const { return static_cast<std::size_t>(features.rows()); }
  [[nodiscard]] std::size_t positives() const;
};

// Throws std::invalid_argument when the sizes of the three members disagree, a label is not 0
// or 1, or a feature is not finite. Every learning entry point calls it first.
void check_labelled_set(const LabelledSet& set);

struct ValidColumns {
  LabelledSet set;                // the columns whose features are all finite, in their order
  std::vector<std::size_t> kept;  // index of each kept column in the input
  std::size_t excluded = 0;       // columns with a NaN or infinite feature (invalid descriptors)
};

// The finite columns of `set`: invalid descriptors are counted and never reach the classifier.
ValidColumns keep_finite_columns(const LabelledSet& set);

// The columns `indices` of `set`, in that order.
LabelledSet select_columns(const LabelledSet& set, const std::vector<std::size_t>& indices);

}  // namespace graspd
