// knn_index.cpp — nanoflann k-d tree behind KnnIndex (nanoflann stays out of the header).
#include "core/search/knn_index.h"

#include <nanoflann.hpp>

namespace graspd {
namespace {

struct MatrixAdaptor {
  const Eigen::Matrix3Xf& points;
  [[nodiscard]] std::size_t kdtree_get_point_count() const {
    return static_cast<std::size_t>(points.cols());
  }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return points(static_cast<Eigen::Index>(dim), static_cast<Eigen::Index>(i));
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, MatrixAdaptor>,
                                                 MatrixAdaptor, 3, std::uint32_t>;
}  // namespace

struct KnnIndex::Impl {
  MatrixAdaptor adaptor;
  Tree tree;
  explicit Impl(const Eigen::Matrix3Xf& points)
      : adaptor{points}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}
};

KnnIndex::KnnIndex(const Eigen::Matrix3Xf& points) : impl_(std::make_unique<Impl>(points)) {}
KnnIndex::~KnnIndex() = default;

void KnnIndex::knn_search(const Eigen::Vector3f& query, int k, std::vector<std::uint32_t>& indices,
                          std::vector<float>& squared_distances) const {
  const std::size_t want = k > 0 ? static_cast<std::size_t>(k) : 0;
  indices.resize(want);
  squared_distances.resize(want);
  if (want == 0) return;
  const std::size_t found =
      impl_->tree.knnSearch(query.data(), want, indices.data(), squared_distances.data());
  indices.resize(found);
  squared_distances.resize(found);
}

}  // namespace graspd
