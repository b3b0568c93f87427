// knn_index.h — k-nearest-neighbour search over a cloud's positions (a k-d tree, nanoflann).
//
// The index refers to the position matrix it was built from (no copy): that matrix must
// outlive the index and must not change. Queries are const and safe from many threads.
// Results are sorted by increasing distance; ties keep a deterministic order.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

namespace graspd {

class KnnIndex {
 public:
  explicit KnnIndex(const Eigen::Matrix3Xf& points);
  ~KnnIndex();
  KnnIndex(const KnnIndex&) = delete;
  KnnIndex& operator=(const KnnIndex&) = delete;

  // The min(k, n) points nearest to `query` (a point of the cloud finds itself first).
  void knn_search(const Eigen::Vector3f& query, int k, std::vector<std::uint32_t>& indices,
                  std::vector<float>& squared_distances) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd
