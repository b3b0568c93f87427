// group_folds.cpp — greedy stratified assignment of whole groups to folds.
#include "core/learning/group_folds.h"

#include <algorithm>
#include <map>
#include <random>
#include <stdexcept>
#include <string>

namespace graspd {
namespace {

struct Group {
  std::int64_t id = 0;
  int successes = 0, failures = 0;
  std::uint64_t order = 0;  // seeded random tie-break
};

}  // namespace

GroupFolds stratified_group_folds(const std::vector<std::uint8_t>& labels,
                                  const std::vector<std::int64_t>& groups, int requested,
                                  std::uint64_t seed) {
  if (labels.size() != groups.size())
    throw std::invalid_argument("folds: " + std::to_string(labels.size()) + " labels for " +
                                std::to_string(groups.size()) + " groups");
  if (requested < 2) throw std::invalid_argument("folds: at least 2 folds");
  std::map<std::int64_t, Group> by_id;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    Group& g = by_id[groups[i]];
    g.id = groups[i];
    (labels[i] ? g.successes : g.failures) += 1;
  }
  int groups_with_success = 0, groups_with_failure = 0;
  for (const auto& [id, g] : by_id) {
    groups_with_success += g.successes > 0;
    groups_with_failure += g.failures > 0;
  }
  GroupFolds result;
  result.requested = requested;
  result.folds = std::min({requested, groups_with_success, groups_with_failure});
  if (result.folds < 2)
    throw std::invalid_argument(
        "folds: cross-validation needs successes and failures in at least two grasp points each "
        "(" +
        std::to_string(groups_with_success) + " points with a success, " +
        std::to_string(groups_with_failure) + " with a failure)");

  std::vector<Group> order;
  std::mt19937_64 rng(seed);
  for (auto& [id, g] : by_id) {
    g.order = rng();
    order.push_back(g);
  }
  // Groups with many attempts of one class first: placing them early leaves room to balance.
  std::sort(order.begin(), order.end(), [](const Group& a, const Group& b) {
    const int lean_a = std::abs(a.successes - a.failures),
              lean_b = std::abs(b.successes - b.failures);
    if (lean_a != lean_b) return lean_a > lean_b;
    return a.order < b.order;
  });
  const auto k = static_cast<std::size_t>(result.folds);
  std::vector<double> fold_successes(k, 0.0), fold_failures(k, 0.0);
  double total_successes = 0, total_failures = 0;
  for (const Group& g : order) {
    total_successes += g.successes;
    total_failures += g.failures;
  }
  std::map<std::int64_t, int> fold_of_group;
  for (const Group& g : order) {
    // The fold whose shares of each class stay closest to 1/k after taking this group.
    std::size_t best = 0;
    double best_cost = 0.0;
    for (std::size_t f = 0; f < k; ++f) {
      double cost = 0.0;
      for (std::size_t h = 0; h < k; ++h) {
        const double s = fold_successes[h] + (h == f ? g.successes : 0);
        const double x = fold_failures[h] + (h == f ? g.failures : 0);
        const double ds = s / total_successes - 1.0 / static_cast<double>(k);
        const double dx = x / total_failures - 1.0 / static_cast<double>(k);
        cost += ds * ds + dx * dx;
      }
      if (f == 0 || cost < best_cost) {
        best = f;
        best_cost = cost;
      }
    }
    fold_successes[best] += g.successes;
    fold_failures[best] += g.failures;
    fold_of_group[g.id] = static_cast<int>(best);
  }
  result.fold_of.reserve(labels.size());
  for (std::int64_t id : groups) result.fold_of.push_back(fold_of_group[id]);
  return result;
}

}  // namespace graspd
