// main.cpp — what another project does with an installed graspd: normals and DCH on a cloud of
// its own, a baseline through the PCL module, and an SVM scored by its AUC. Prints one line per
// step for tests/cmake_consumer.sh to check.
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/features/compute_descriptors.h"
#include "core/features/dch.h"
#include "core/features/normals.h"
#include "core/learning/roc.h"
#include "core/learning/svm_classifier.h"

int main() {
  // A sphere of radius 5 cm, 2000 points on a Fibonacci lattice, with no normals.
  graspd::PointCloud ball;
  const int n = 2000;
  ball.points.resize(3, n);
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z);
    const double phi = i * M_PI * (3.0 - std::sqrt(5.0));
    ball.points.col(i) =
        0.05f * Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z).cast<float>();
  }
  graspd::estimate_normals(ball);
  std::printf("normals: %d\n", static_cast<int>(ball.normals.cols()));

  const std::vector<graspd::DescriptorQuery> queries = graspd::queries_for_all_points(ball.size());
  const graspd::DescriptorSet dch =
      graspd::compute_dch(ball, queries, graspd::dch_preset("schulz2017-grasp"));
  std::printf("dch: %d x %d, %zu ok\n", static_cast<int>(dch.values.rows()),
              static_cast<int>(dch.values.cols()), dch.count(graspd::DescriptorStatus::ok));

  graspd::DescriptorParams shot;
  shot.method = graspd::DescriptorMethod::shot;
  shot.baseline.radius_m = 0.02;
  const std::vector<graspd::DescriptorQuery> first = {{.point = 0}};
  std::printf("shot: %d values\n",
              static_cast<int>(graspd::compute_descriptors(ball, first, shot).values.rows()));

  // Upper half "succeeds": an SVM on the DCH descriptors separates the two halves.
  graspd::LabelledSet set;
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < n; i += 10)
    if (dch.status[static_cast<std::size_t>(i)] == graspd::DescriptorStatus::ok) kept.push_back(i);
  set.features = dch.values(Eigen::all, kept);
  for (const Eigen::Index i : kept) {
    set.labels.push_back(ball.points(2, i) > 0.0f ? 1 : 0);
    set.groups.push_back(i);
  }
  const graspd::SvmModel model = graspd::train_svm(set, {});
  const Eigen::VectorXd scores = model.decision_values(set.features);
  std::printf("svm: training AUC %.2f\n", graspd::roc_curve(scores, set.labels).auc);
  return 0;
}
