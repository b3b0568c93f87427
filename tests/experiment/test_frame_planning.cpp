// The model as a planner on a frame (frame_planning.h): with object_only no candidate lies on
// the table, spacing thins the candidates, the best picks are never near-copies, the plan is the
// same for any thread count, and a model of another row's dimension is refused.
#include <gtest/gtest.h>

#include <cmath>

#include "core/features/normals.h"
#include "core/learning/svm_classifier.h"
#include "server/experiment/frame_planning.h"

namespace graspd {
namespace {

// A table (z = 0) with a 6 cm box on it, seen from above and to the side.
PointCloud table_with_box() {
  std::vector<Eigen::Vector3f> points;
  for (float i = -40; i <= 40; ++i)
    for (float j = -40; j <= 40; ++j) points.emplace_back(0.005f * i, 0.005f * j, 0.0f);
  for (float i = 0; i <= 30; ++i)
    for (float j = 0; j <= 30; ++j) {
      points.emplace_back(-0.03f + 0.002f * i, -0.03f + 0.002f * j, 0.06f);
      points.emplace_back(-0.03f, -0.03f + 0.002f * i, 0.002f * j);
    }
  PointCloud c;
  c.points.resize(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t k = 0; k < points.size(); ++k)
    c.points.col(static_cast<Eigen::Index>(k)) = points[k];
  c.sensor_origin = Eigen::Vector3f(-0.6f, 0.0f, 0.5f);
  estimate_normals(c, NormalParams{}, 1);
  return c;
}

// A model of the roll alone (sin 2α, cos 2α): 90° succeeds, 0° fails.
SvmModel roll_model() {
  LabelledSet set;
  set.features.resize(2, 40);
  for (int k = 0; k < 40; ++k) {
    const double roll = (k % 2 ? 90.0 : 0.0) + 0.5 * k;
    set.features.col(k) << static_cast<float>(std::sin(2 * roll * M_PI / 180)),
        static_cast<float>(std::cos(2 * roll * M_PI / 180));
    set.labels.push_back(k % 2 ? 1 : 0);
    set.groups.push_back(k);
  }
  return train_svm(set, SvmParams{});
}

TEST(FramePlanning, ObjectOnlySpacingAndDistinctPicks) {
  const PointCloud scene = table_with_box();
  const SvmModel model = roll_model();
  FramePlanParams params;
  params.object_only = true;
  params.top_k = 4;
  const FramePlan plan = plan_frame(scene, {}, model, "roll", params);
  ASSERT_TRUE(plan.support && plan.support->found);
  for (const std::uint32_t p : plan.points) EXPECT_GT(scene.points(2, p), 0.004f) << p;
  ASSERT_EQ(plan.scores.size(), plan.points.size() * 4);
  ASSERT_EQ(plan.best.size(), 4u);
  for (std::size_t i = 0; i < plan.best.size(); ++i) {
    EXPECT_EQ(params.angles_deg[plan.best[i] % 4], 90.0) << "the roll model's best roll";
    for (std::size_t j = 0; j < i; ++j) {
      const auto a = plan.points[plan.best[i] / 4], b = plan.points[plan.best[j] / 4];
      EXPECT_GE((scene.points.col(a) - scene.points.col(b)).norm(), params.distinct_m)
          << "a near-copy of an earlier pick";
    }
  }
  // Without suppression the best are neighbours at the same roll: all scores tie.
  FramePlanParams copies = params;
  copies.distinct_m = 0.0f;
  const FramePlan tied = plan_frame(scene, {}, model, "roll", copies);
  EXPECT_LT((scene.points.col(tied.points[tied.best[0] / 4]) -
             scene.points.col(tied.points[tied.best[1] / 4]))
                .norm(),
            params.distinct_m);
  // Spacing thins the candidates; two threads plan the same.
  FramePlanParams thinned = params;
  thinned.spacing_m = 0.01f;
  thinned.threads = 1;
  const FramePlan one = plan_frame(scene, {}, model, "roll", thinned);
  EXPECT_LT(one.points.size(), plan.points.size() / 5);
  thinned.threads = 2;
  const FramePlan two = plan_frame(scene, {}, model, "roll", thinned);
  EXPECT_EQ(one.points, two.points);
  EXPECT_EQ(one.scores, two.scores);
  EXPECT_EQ(one.best, two.best);
  // Every point, the table included, without object_only.
  FramePlanParams all;
  EXPECT_EQ(plan_frame(scene, {}, model, "roll", all).points.size(),
            static_cast<std::size_t>(scene.points.cols()));
  EXPECT_THROW(plan_frame(scene, {}, model, "dch", params), std::invalid_argument);
}

}  // namespace
}  // namespace graspd
