// The paper's object sets: the authors' can, hammer and drill have the documented sizes and
// masses (data/objects/SOURCES.md), the listed poses, and the paper's configuration sweeps them
// with both angle sets and the PR2 head camera.
#include <gtest/gtest.h>

#include <filesystem>

#include "physics/sweeps/paper_sweeps.h"

namespace graspd {
namespace {

const std::string kObjects = GRASPD_DATA_DIR "/objects";
// The drill's decomposition takes seconds: one cache for the whole suite.
const std::string kCache = (std::filesystem::temp_directory_path() / "graspd_test_hulls").string();

PaperSweepOptions paper_options(ObjectSet set, bool scaled) {
  PaperSweepOptions options;
  options.object_set = set;
  options.scaled = scaled;
  options.objects_dir = kObjects;
  options.cache_dir = kCache;
  return options;
}

Eigen::Vector3f extent(const TriangleMesh& mesh) {
  return mesh.vertices.rowwise().maxCoeff() - mesh.vertices.rowwise().minCoeff();
}

TEST(PaperObjects, TheAuthorsObjectsHaveTheirDocumentedSizesAndMasses) {
  const std::vector<PaperObject> objects = paper_objects(ObjectSet::schulz2017, kObjects, kCache);
  ASSERT_EQ(objects.size(), 3u);
  const PaperObject& can = objects[0];
  const PaperObject& drill = objects[1];
  const PaperObject& hammer = objects[2];
  EXPECT_EQ(can.name, "can");
  EXPECT_NEAR(extent(can.mesh).x(), 0.066f, 0.0005f);  // radius 0.033 m
  EXPECT_NEAR(extent(can.mesh).z(), 0.23f, 1e-5f);
  EXPECT_DOUBLE_EQ(can.body->mass_kg, 0.39);
  EXPECT_EQ(can.body->shape.hulls.size(), 1u);
  EXPECT_DOUBLE_EQ(drill.body->mass_kg, 0.5);
  // Hammer: shaft r 0.015 × 0.2 along z, head r 0.02 × 0.1 along y centred at z = 0.1.
  EXPECT_DOUBLE_EQ(hammer.body->mass_kg, 0.39);
  ASSERT_EQ(hammer.body->shape.hulls.size(), 2u);
  const Eigen::Vector3f size = extent(hammer.mesh);
  EXPECT_NEAR(size.y(), 0.1f, 0.001f);
  EXPECT_NEAR(size.x(), 0.04f, 0.0005f);
  EXPECT_NEAR(size.z(), 0.1f + 0.12f, 0.001f);  // from −0.1 (shaft) to 0.12 (head top)
  EXPECT_NEAR(hammer.mesh.vertices.row(2).maxCoeff(), 0.12f, 0.001f);
  std::size_t in_paper = 0;
  for (const PaperObject& object : objects)
    for (const NamedPose& pose : object.poses) in_paper += pose.in_paper;
  EXPECT_EQ(in_paper, 7u);  // can 2, drill 3, hammer 2
}

TEST(PaperObjects, ThePaperConfigurationSweepsBothAngleSetsFromThePr2Head) {
  const std::vector<PaperSweep> sweeps = paper_sweeps(paper_options(ObjectSet::schulz2017, false));
  ASSERT_EQ(sweeps.size(), 2u);
  EXPECT_EQ(sweeps[0].config.angles_deg, angle_set(4));
  EXPECT_EQ(sweeps[1].config.angles_deg, angle_set(5));
  const Eigen::Vector3f camera = sweeps[0].config.camera_offset;
  const double elevation_deg =
      std::atan2(camera.z(), std::hypot(camera.x(), camera.y())) * 180.0 / M_PI;
  EXPECT_NEAR(elevation_deg, 41.0, 0.5);
  EXPECT_EQ(sweeps[0].config.sampler, GraspSampler::labels);
  EXPECT_EQ(sweeps[0].config.object_set, "schulz2017");
  EXPECT_DOUBLE_EQ(sweeps[0].config.support_height_m, kLowTableTop_m);
  // Judged as the authors' Gazebo set-up judged it: grasp fix, the turn upwards, no shake.
  for (const PaperSweep& sweep : sweeps) {
    EXPECT_EQ(sweep.config.physics.success_model, SuccessModel::grasp_fix);
    EXPECT_TRUE(sweep.config.physics.reorient);
    EXPECT_FALSE(sweep.config.physics.shake);
  }
  const std::vector<PaperSweep> scaled = paper_sweeps(paper_options(ObjectSet::schulz2017, true));
  std::size_t paper_poses = 0, scaled_poses = 0;
  for (const SweepObject& o : sweeps[0].config.objects) paper_poses += o.start_orientations.size();
  for (const SweepObject& o : scaled[0].config.objects) scaled_poses += o.start_orientations.size();
  EXPECT_EQ(paper_poses, 7u);
  EXPECT_EQ(scaled_poses, 10u);
  const std::vector<PaperSweep> stock = paper_sweeps(paper_options(ObjectSet::gazebo, false));
  EXPECT_EQ(stock[0].config.object_set, "gazebo");
  EXPECT_EQ(stock[0].config.objects[0].object->name, "can");
}

}  // namespace
}  // namespace graspd
