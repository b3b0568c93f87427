// group_folds.h — stratified group k-fold assignment for cross-validation.
//
// Every attempt of one group (the rolls of one grasp point) lands in the same fold: a
// rotation-invariant descriptor gives the same vector at every roll, so splitting a group would
// put identical vectors on both sides and inflate the validation score. Within that rule the
// folds are stratified: groups are visited in a seeded random order (larger and more one-sided
// groups first, as they are the hardest to place) and each goes to the fold that keeps the
// folds' success and failure counts closest to equal shares.
//
// k is reduced when the data cannot fill k folds with both classes: the fold count is at most
// the number of groups that contain a success and at most the number that contain a failure.
// Deterministic for the same groups, labels and seed.
#pragma once

#include <cstdint>
#include <vector>

namespace graspd {

struct GroupFolds {
  std::vector<int> fold_of;  // per attempt, in [0, folds)
  int folds = 0;             // the folds actually made (≤ requested)
  int requested = 0;
};

// Throws std::invalid_argument on size mismatch, requested < 2, or data that cannot fill two
// folds with both classes.
GroupFolds stratified_group_folds(const std::vector<std::uint8_t>& labels,
                                  const std::vector<std::int64_t>& groups, int requested,
                                  std::uint64_t seed);

}  // namespace graspd
