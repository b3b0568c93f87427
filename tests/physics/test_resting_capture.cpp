// Sensing an object resting on the table, and cropping the view: to the object's points (by the
// mesh each ray hit) or without the support's plane (RANSAC). A cropped cloud is a subset of
// the full view, point for point and pixel for pixel.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <map>

#include "physics/objects/object_library.h"
#include "physics/sensing/resting_capture.h"

namespace graspd {
namespace {

const std::string kObjects = GRASPD_DATA_DIR "/objects";

struct Scene {
  LoadedObject object = load_object("drill", kObjects);
  LoadedObject table = load_object("table", kObjects);
  float table_top_m = table.mesh.vertices.row(2).maxCoeff();

  RestingCapture capture(CaptureCrop crop) const {
    DepthCameraParams params;
    params.width = 320;
    params.height = 240;
    return capture_resting_object(object.mesh, &table.mesh, {}, std::nullopt, std::nullopt, params,
                                  2, crop);
  }
};

// Every kept point equals the full view's point of the same pixel.
void expect_subset_of(const PointCloud& part, const PointCloud& whole) {
  std::map<std::uint32_t, Eigen::Index> column_of_pixel;
  for (Eigen::Index i = 0; i < whole.points.cols(); ++i)
    column_of_pixel[whole.source_index[static_cast<std::size_t>(i)]] = i;
  ASSERT_EQ(part.source_index.size(), part.size());
  for (std::size_t i = 0; i < part.size(); ++i) {
    const auto it = column_of_pixel.find(part.source_index[i]);
    ASSERT_NE(it, column_of_pixel.end()) << "pixel " << part.source_index[i];
    EXPECT_EQ(part.points.col(static_cast<Eigen::Index>(i)), whole.points.col(it->second));
  }
  EXPECT_EQ(part.sensor_origin, whole.sensor_origin);
}

TEST(RestingCapture, TheObjectCropKeepsExactlyThePointsOnTheObject) {
  const Scene scene;
  const RestingCapture whole = scene.capture(CaptureCrop::none);
  const RestingCapture object = scene.capture(CaptureCrop::object);
  EXPECT_EQ(whole.cropped_points, 0u);
  ASSERT_GT(object.cloud.size(), 500u);
  EXPECT_EQ(object.cloud.size() + object.cropped_points, whole.cloud.size());
  expect_subset_of(object.cloud, whole.cloud);
  // On the placed drill: inside its bounds, none on the table top.
  const TriangleMesh placed =
      transformed(scene.object.mesh, object.object_pose.rotation, object.object_pose.translation);
  const Eigen::Vector3f low = placed.vertices.rowwise().minCoeff().array() - 0.001f;
  const Eigen::Vector3f high = placed.vertices.rowwise().maxCoeff().array() + 0.001f;
  for (Eigen::Index i = 0; i < object.cloud.points.cols(); ++i) {
    const Eigen::Vector3f p = object.cloud.points.col(i);
    ASSERT_TRUE((p.array() >= low.array()).all() && (p.array() <= high.array()).all())
        << p.transpose();
  }
  // What it left out is the table: the view's points in the drill's bounds clear of the top
  // are all kept.
  std::size_t in_bounds = 0;
  for (Eigen::Index i = 0; i < whole.cloud.points.cols(); ++i) {
    const Eigen::Vector3f p = whole.cloud.points.col(i);
    if ((p.array() >= low.array()).all() && (p.array() <= high.array()).all() &&
        p.z() > scene.table_top_m + 0.002f)
      ++in_bounds;
  }
  EXPECT_GE(object.cloud.size(), in_bounds);
}

TEST(RestingCapture, DroppingThePlaneLeavesTheObjectAndNothingUnderTheTop) {
  const Scene scene;
  const RestingCapture whole = scene.capture(CaptureCrop::none);
  const RestingCapture object = scene.capture(CaptureCrop::object);
  const RestingCapture dropped = scene.capture(CaptureCrop::drop_plane);
  expect_subset_of(dropped.cloud, whole.cloud);
  EXPECT_EQ(dropped.cloud.size() + dropped.cropped_points, whole.cloud.size());
  for (Eigen::Index i = 0; i < dropped.cloud.points.cols(); ++i)
    ASSERT_GT(dropped.cloud.points(2, i), scene.table_top_m + 0.005f);
  // The RANSAC plane leaves what stands 1 cm clear of it: most of the drill.
  EXPECT_GT(static_cast<double>(dropped.cloud.size()),
            0.9 * static_cast<double>(object.cloud.size()));
  EXPECT_LE(dropped.cloud.size(), object.cloud.size() + object.cloud.size() / 20);
}

TEST(RestingCapture, CropNamesAndAPlaneWithoutSupport) {
  EXPECT_EQ(parse_capture_crop("drop_plane"), CaptureCrop::drop_plane);
  EXPECT_STREQ(to_string(CaptureCrop::object), "object");
  EXPECT_THROW(parse_capture_crop("table"), std::invalid_argument);
  const LoadedObject can = load_object("can", kObjects);
  EXPECT_THROW(capture_resting_object(can.mesh, nullptr, {}, std::nullopt, std::nullopt, {}, 1,
                                      CaptureCrop::drop_plane),
               std::invalid_argument);
  DepthCameraParams small;
  small.width = 160;
  small.height = 120;
  const RestingCapture alone = capture_resting_object(can.mesh, nullptr, {}, std::nullopt,
                                                      std::nullopt, small, 1, CaptureCrop::object);
  EXPECT_GT(alone.cloud.size(), 100u);
  EXPECT_EQ(alone.cropped_points, 0u);  // nothing else is in that view
}

}  // namespace
}  // namespace graspd
