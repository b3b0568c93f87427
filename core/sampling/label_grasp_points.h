// label_grasp_points.h — the authors' grasp-point sampler (paper Section 6.1): every point of the
// sensed object is labelled by its DCH with the `schulz2017-label` preset (32 values), points
// are grouped into label classes, each class is split into spatial clusters by DBSCAN, and each
// cluster gives one grasp point: its centroid, with the mean of its normals. The number of grasp
// points is therefore a property of the surface, not a parameter.
//
// The authors classified the label descriptors with an SVM trained on a codebook learnt from
// their own clouds (not published in a form we may reuse); here the classes come from seeded
// k-means on the label descriptors of the cloud itself (kmeans.h), a stand-in that keeps the
// rest of the procedure exact:
// - a class is dropped when it holds fewer than min_class_fraction of the valid points, or
//   fewer than min_class_points;
// - DBSCAN within the class with eps 0.01 m and at least 30 points (the authors' settings);
// - a cluster is dropped when it holds fewer than min_cluster_fraction of its class's points;
// - the normal is the mean of the cluster's normals whose x and y both lie within one standard
//   deviation of the mean (as the authors filtered them), normalised.
// Points whose label descriptor is invalid (degenerate frame) take part in no class.
//
// Units: metres. Deterministic for a cloud, parameters and seed, whatever the thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "core/geometry/point_cloud.h"
#include "core/sampling/grasp_point_sampling.h"

namespace graspd {

struct LabelGraspPointParams {
  int label_classes = 7;  // k of the stand-in classifier
  float dbscan_eps_m = 0.01f;
  int dbscan_min_points = 30;
  double min_class_fraction = 0.1;
  int min_class_points = 10;
  double min_cluster_fraction = 0.1;
  std::uint64_t seed = 1;
};

struct LabelGraspPoints {
  std::vector<GraspPoint> points;  // in class order, then cluster order
  std::vector<int> point_class;    // per cloud point: its label class, −1 when invalid
  std::size_t invalid_descriptors = 0;
  int classes_kept = 0;
};

// Throws std::invalid_argument on a cloud without normals or bad parameters.
LabelGraspPoints sample_grasp_points_by_labels(const PointCloud& cloud,
                                               const LabelGraspPointParams& params = {},
                                               int threads = 0);

}  // namespace graspd
