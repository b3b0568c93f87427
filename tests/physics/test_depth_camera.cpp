// The synthetic depth camera: geometry of a known plane, the noise model's bounds and
// statistics, determinism, grazing dropouts, a real scene (the drill on the table), bad input.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstring>

#include "core/features/dch.h"
#include "core/features/normals.h"
#include "physics/objects/gazebo_model.h"
#include "physics/objects/mesh_cleaning.h"
#include "physics/objects/primitives.h"
#include "physics/sensing/depth_camera.h"

namespace graspd {
namespace {

// A 10 m × 10 m slab whose top face is the plane z = 0.
std::vector<PlacedMesh> floor_scene() {
  PlacedMesh slab{box_mesh({10.0f, 10.0f, 0.2f}), {}};
  slab.pose.translation = Eigen::Vector3f(0.0f, 0.0f, -0.1f);
  return {slab};
}

CameraPose looking_down(float height) {
  CameraPose pose;
  pose.position = Eigen::Vector3f(0.0f, 0.0f, height);
  pose.look_at = Eigen::Vector3f::Zero();
  pose.up = Eigen::Vector3f::UnitY();
  return pose;
}

DepthCameraParams small_image() {
  DepthCameraParams p;
  p.width = 160;
  p.height = 120;
  return p;
}

TEST(DepthCamera, APlaneLandsAtItsDepth) {
  const DepthCamera camera(floor_scene());
  const PointCloud cloud = camera.capture(looking_down(1.0f), small_image());
  ASSERT_EQ(cloud.size(), 160u * 120u);  // the slab fills the view
  EXPECT_LT(cloud.points.row(2).cwiseAbs().maxCoeff(), 1e-5f);
  EXPECT_EQ(*cloud.sensor_origin, Eigen::Vector3f(0, 0, 1));
  // Field of view: the image corners see the plane at ±tan(29°) × ±tan(22.5°) metres.
  EXPECT_NEAR(cloud.points.row(0).maxCoeff(), std::tan(29.0 * M_PI / 180) * (1 - 1.0 / 160), 2e-3);
  EXPECT_NEAR(cloud.points.row(1).maxCoeff(), std::tan(22.5 * M_PI / 180) * (1 - 1.0 / 120), 2e-3);
  EXPECT_EQ(cloud.source_index[161], 161u);
}

TEST(DepthCamera, NoisyPlaneStaysWithinTheModelsBound) {
  const DepthCamera camera(floor_scene());
  DepthCameraParams params = small_image();
  params.noise.enabled = true;
  const PointCloud cloud = camera.capture(looking_down(1.0f), params);
  ASSERT_GT(cloud.size(), 160u * 120u * 9 / 10);
  // Depth 1 m: σ = 0.0012 + 0.0019 × 0.6² m; quantisation step 0.0025 m. Depth error shows
  // as z because the camera looks straight down.
  const double sigma = 0.0012 + 0.0019 * 0.36, step = 0.0025;
  const double bound = 5.0 * sigma + step;
  EXPECT_LT(cloud.points.row(2).cwiseAbs().maxCoeff(), bound);
  const double mean = cloud.points.row(2).cast<double>().mean();
  const double variance = (cloud.points.row(2).cast<double>().array() - mean).square().mean();
  EXPECT_NEAR(mean, 0.0, 3e-4);
  EXPECT_NEAR(std::sqrt(variance), std::sqrt(sigma * sigma + step * step / 12.0), 0.3e-3);
}

TEST(DepthCamera, CapturesAreDeterministic) {
  const DepthCamera camera(floor_scene());
  DepthCameraParams params = small_image();
  params.noise.enabled = true;
  const PointCloud a = camera.capture(looking_down(1.2f), params, 1);
  const PointCloud b = camera.capture(looking_down(1.2f), params, 2);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.points.data(), b.points.data(), sizeof(float) * a.points.size()));
  EXPECT_EQ(a.source_index, b.source_index);
  params.noise.seed = 99;
  const PointCloud c = camera.capture(looking_down(1.2f), params, 2);
  EXPECT_FALSE(c.size() == a.size() && c.points == a.points);
}

TEST(DepthCamera, GrazingRaysReturnNothingWithNoise) {
  const DepthCamera camera(floor_scene());
  CameraPose grazing;
  grazing.position = Eigen::Vector3f(0.0f, 0.0f, 0.05f);
  grazing.look_at = Eigen::Vector3f(2.0f, 0.0f, 0.0f);  // about 1.4° above the plane
  DepthCameraParams params = small_image();
  params.vertical_fov_deg = 2.0;
  EXPECT_GT(camera.capture(grazing, params).size(), 0u);
  params.noise.enabled = true;
  EXPECT_EQ(camera.capture(grazing, params).size(), 0u);
}

TEST(DepthCamera, TheDrillOnTheTableGivesACloudDchCanDescribe) {
  const std::string objects = GRASPD_DATA_DIR "/objects";
  PlacedMesh table{collision_mesh(read_gazebo_model(objects + "/table")), {}};
  PlacedMesh drill{clean_mesh(collision_mesh(read_gazebo_model(objects + "/cordless_drill"))), {}};
  drill.pose.translation = Eigen::Vector3f(0.0f, 0.0f, 1.015f);  // on the table top
  const DepthCamera camera({table, drill});
  DepthCameraParams params;
  params.noise.enabled = true;
  PointCloud cloud = camera.capture(CameraPose{}, params);
  ASSERT_GT(cloud.size(), 100000u);
  std::size_t on_drill = 0;
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    const Eigen::Vector3f p = cloud.points.col(i);
    ASSERT_GT(p.z(), 1.015f - 0.02f) << "nothing is visible below the table top";
    if (p.z() > 1.03f && std::fabs(p.x()) < 0.2f && std::fabs(p.y()) < 0.2f) ++on_drill;
  }
  EXPECT_GT(on_drill, 5000u);
  estimate_normals(cloud);
  const auto queries = queries_for_all_points(cloud.size());
  DchParams dch = dch_preset("schulz2017-grasp");
  dch.radius_m = 0.02;
  const DescriptorSet set = compute_dch(cloud, queries, dch);
  EXPECT_EQ(set.invalid_count(), 0u);
}

TEST(DepthCamera, BadInputIsAClearError) {
  EXPECT_THROW(DepthCamera(std::vector<PlacedMesh>{}), std::invalid_argument);
  const DepthCamera camera(floor_scene());
  DepthCameraParams params = small_image();
  params.width = 0;
  EXPECT_THROW((void)camera.capture(looking_down(1.0f), params), std::invalid_argument);
  params = small_image();
  params.horizontal_fov_deg = 0.0;
  EXPECT_THROW((void)camera.capture(looking_down(1.0f), params), std::invalid_argument);
  params = small_image();
  params.max_range_m = params.min_range_m;
  EXPECT_THROW((void)camera.capture(looking_down(1.0f), params), std::invalid_argument);
  CameraPose same;
  same.look_at = same.position;
  EXPECT_THROW((void)camera.capture(same, small_image()), std::invalid_argument);
  CameraPose parallel = looking_down(1.0f);
  parallel.up = Eigen::Vector3f::UnitZ();
  EXPECT_THROW((void)camera.capture(parallel, small_image()), std::invalid_argument);
}

}  // namespace
}  // namespace graspd
