// labelled_set.cpp — checks and column selection for labelled sets.
#include "core/learning/labelled_set.h"

#include <stdexcept>
#include <string>

namespace graspd {

std::size_t LabelledSet::positives() const {
  std::size_t count = 0;
  for (std::uint8_t label : labels) count += label == 1;
  return count;
}

void check_labelled_set(const LabelledSet& set) {
  const auto n = static_cast<std::size_t>(set.features.cols());
  if (set.labels.size() != n || set.groups.size() != n)
    throw std::invalid_argument("labelled set: " + std::to_string(n) + " feature columns, " +
                                std::to_string(set.labels.size()) + " labels and " +
                                std::to_string(set.groups.size()) + " groups");
  for (std::size_t i = 0; i < n; ++i)
    if (set.labels[i] > 1)
      throw std::invalid_argument("labelled set: label " + std::to_string(set.labels[i]) +
                                  " of column " + std::to_string(i) + " is neither 0 nor 1");
  if (!set.features.allFinite())
    throw std::invalid_argument(
        "labelled set: a feature is NaN or infinite (drop invalid descriptors first)");
}

ValidColumns keep_finite_columns(const LabelledSet& set) {
  ValidColumns result;
  for (Eigen::Index i = 0; i < set.features.cols(); ++i) {
    if (set.features.col(i).allFinite())
      result.kept.push_back(static_cast<std::size_t>(i));
    else
      ++result.excluded;
  }
  result.set = select_columns(set, result.kept);
  return result;
}

LabelledSet select_columns(const LabelledSet& set, const std::vector<std::size_t>& indices) {
  LabelledSet out;
  out.features.resize(set.features.rows(), static_cast<Eigen::Index>(indices.size()));
  out.labels.reserve(indices.size());
  out.groups.reserve(indices.size());
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const std::size_t i = indices[k];
    if (i >= set.size()) throw std::out_of_range("select_columns: column " + std::to_string(i));
    out.features.col(static_cast<Eigen::Index>(k)) = set.features.col(static_cast<Eigen::Index>(i));
    out.labels.push_back(set.labels[i]);
    out.groups.push_back(set.groups[i]);
  }
  return out;
}

}  // namespace graspd
