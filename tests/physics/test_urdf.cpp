// URDF objects as PyBullet's object sets ship them: one link, a visual mesh, a collision OBJ
// already split into convex parts. The parts are used as they are (no decomposition), the
// mass and friction are the file's, a sweep runs on the object, and bad files are clear errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "physics/objects/obj_parts.h"
#include "physics/objects/object_library.h"
#include "physics/objects/urdf_model.h"
#include "physics/simulation/bullet_world.h"
#include "physics/sweeps/sweep.h"

namespace graspd {
namespace {

const std::string kObjects = GRASPD_DATA_DIR "/objects";
const std::string kTee = kObjects + "/urdf_tee/tee.urdf";

TEST(Urdf, APyBulletObjectLoadsWithItsConvexParts) {
  const LoadedObject tee = load_object(kTee, kObjects);
  EXPECT_EQ(tee.name, "tee");
  ASSERT_TRUE(tee.model.mass_kg.has_value());
  EXPECT_DOUBLE_EQ(*tee.model.mass_kg, 0.39);
  ASSERT_EQ(tee.model.collisions.size(), 1u);
  EXPECT_DOUBLE_EQ(tee.model.collisions[0].mu, 0.8);
  EXPECT_NEAR(tee.model.inertial_pose.translation.z(), 0.02f, 1e-6f);
  EXPECT_DOUBLE_EQ(tee.model.inertia_kgm2(1, 1), 0.0013);
  // The two OBJ objects are the two parts: the shaft and the head.
  ASSERT_EQ(tee.convex_parts.size(), 2u);
  EXPECT_NEAR(tee.convex_parts[0].row(0).maxCoeff() - tee.convex_parts[0].row(0).minCoeff(), 0.03f,
              1e-5f);
  EXPECT_NEAR(tee.convex_parts[1].row(0).maxCoeff() - tee.convex_parts[1].row(0).minCoeff(), 0.10f,
              1e-5f);
  // The mesh for sensing is the whole T: 0.10 wide, from z = -0.10 to 0.12.
  const AxisAlignedBox bounds = measure(tee.mesh).bounds;
  EXPECT_NEAR(bounds.max.z(), 0.12f, 1e-5f);
  EXPECT_NEAR(bounds.min.z(), -0.10f, 1e-5f);
  EXPECT_NEAR(bounds.size().x(), 0.10f, 1e-5f);

  const auto body = simulated_object(tee.name, tee.mesh, tee.model.mass_kg,
                                     tee.model.collisions[0].mu, "", tee.convex_parts);
  EXPECT_TRUE(body->shape.supplied);
  EXPECT_FALSE(body->shape.single_hull);
  ASSERT_EQ(body->shape.hulls.size(), 2u);
  EXPECT_EQ(body->shape.hulls[0].cols(), 8);  // a box's corners
  EXPECT_DOUBLE_EQ(body->mass_kg, 0.39);
  EXPECT_DOUBLE_EQ(body->friction, 0.8);
  // Without supplied parts the same mesh goes through the decomposition.
  EXPECT_FALSE(simulated_object(tee.name, tee.mesh, 0.39, 0.8, "")->shape.supplied);
}

// The file's centre of mass and inertia are the body's (as PyBullet applies them), scaled with
// the mass it is given; without them they come from the pieces.
TEST(Urdf, TheFilesCentreOfMassAndInertiaAreTheBodys) {
  const LoadedObject tee = load_object(kTee, kObjects);
  ASSERT_TRUE(tee.mass_properties.has_value());
  EXPECT_NEAR(tee.mass_properties->centre_m.z(), 0.02f, 1e-6f);
  EXPECT_NEAR(tee.mass_properties->inertia_per_kg_m2(0, 0), 0.0012 / 0.39, 1e-12);
  const auto body =
      simulated_object(tee.name, tee.mesh, 0.78, 0.8, "", tee.convex_parts, tee.mass_properties);
  bullet::World world(9.81, 50);
  btTransform principal;
  const btRigidBody* rigid = world.add_object(body->shape, body->mass_kg, body->friction, {},
                                              principal, &*body->mass_properties);
  EXPECT_NEAR(principal.getOrigin().z(), 0.02, 1e-6);
  // Twice the mass, twice the moments: 2 × (0.0001, 0.0012, 0.0013) in some order.
  const btVector3 inverse = rigid->getInvInertiaDiagLocal();
  std::vector<double> moments = {1.0 / inverse.x(), 1.0 / inverse.y(), 1.0 / inverse.z()};
  std::sort(moments.begin(), moments.end());
  EXPECT_NEAR(moments[0], 0.0002, 1e-7);
  EXPECT_NEAR(moments[1], 0.0024, 1e-7);
  EXPECT_NEAR(moments[2], 0.0026, 1e-7);
  // From the pieces instead: the T's centre of mass is above its middle, not at 2 cm.
  btTransform from_pieces;
  world.add_object(body->shape, body->mass_kg, body->friction, {}, from_pieces);
  EXPECT_GT(std::abs(from_pieces.getOrigin().z() - 0.02), 0.001);
}

TEST(Urdf, ItsGraspsRunInASweep) {
  SweepConfig config;
  config.objects.push_back(sweep_object(kTee, kObjects, "", {Eigen::Matrix3f::Identity()}, {2}));
  config.angles_deg = {0.0, 90.0};
  config.camera.width = 320;
  config.camera.height = 240;
  const SweepPlan plan = plan_sweep(config, 2);
  ASSERT_EQ(plan.attempts.size(), 4u);
  const auto records = run_sweep(plan, 2);
  ASSERT_EQ(records.size(), 4u);
  for (const auto& r : records) {
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->object, "tee");
  }
}

TEST(Urdf, BadFilesAreClearErrors) {
  const std::string dir = testing::TempDir() + "/urdf_" + std::to_string(getpid());
  std::filesystem::create_directories(dir + "/meshes");
  auto expect_error = [&](const std::string& urdf, const std::string& part) {
    std::ofstream(dir + "/x.urdf") << urdf;
    try {
      read_urdf(dir + "/x.urdf");
      ADD_FAILURE() << "accepted: " << urdf;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  const std::string box = "<collision><geometry><box size='0.05 0.05 0.1'/></geometry></collision>";
  expect_error("<robot name='r'><link name='a'>" + box + "</link><link name='b'/></robot>",
               "more than one link");
  expect_error("<robot name='r'><link name='a'><inertial><mass value='0'/></inertial>" + box +
                   "</link></robot>",
               "must be positive");
  expect_error("<robot name='r'><link name='a'/></robot>", "no <collision>");
  expect_error(
      "<robot name='r'><link name='a'><collision><geometry><mesh filename='none.obj'/>"
      "</geometry></collision></link></robot>",
      "mesh 'none.obj' not found");
  expect_error(
      "<robot name='r'><link name='a'><collision><geometry><box size='1 2'/>"
      "</geometry></collision></link></robot>",
      "size needs 3 numbers");
  expect_error("<robot", "not valid XML");
  std::ofstream(dir + "/meshes/bad.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n";
  try {
    read_obj_parts(dir + "/meshes/bad.obj");
    ADD_FAILURE() << "a face naming vertex 9 of 3 was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.obj:4: face names vertex 9 of 3"), std::string::npos)
        << e.what();
  }
  // package:// names resolve beside the URDF; a box is its own convex part, and the mesh's
  // scale applies to its parts.
  std::filesystem::copy_file(kObjects + "/urdf_tee/tee_collision.obj", dir + "/meshes/tee.obj",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir + "/x.urdf")
      << "<robot name='r'><link name='a'><collision><geometry><mesh "
         "filename='package://pkg/meshes/tee.obj' scale='2 2 2'/></geometry></collision>" +
             box + "</link></robot>";
  const UrdfObject parsed = read_urdf(dir + "/x.urdf");
  const std::vector<Eigen::Matrix3Xf> parts = urdf_convex_parts(parsed);
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_NEAR(parts[1].row(0).maxCoeff(), 0.10f, 1e-5f);  // the head, doubled
  EXPECT_NEAR(parts[2].row(2).maxCoeff(), 0.05f, 1e-5f);  // the box
  EXPECT_DOUBLE_EQ(parsed.model.collisions[0].mu, 0.5);   // PyBullet's default
  std::filesystem::remove_all(dir);
}

TEST(Urdf, TheYcbSetLoadsAsTenObjectsNamedByTheirFolders) {
  const std::vector<std::string> set = expand_object_set("ycb", kObjects);
  ASSERT_EQ(set.size(), 10u);
  EXPECT_EQ(set.front(), "ycb/YcbBanana");
  EXPECT_EQ(set.back(), "ycb/YcbTennisBall");
  int sensed_through_parts = 0;
  for (const std::string& spec : set) {
    const LoadedObject object = load_object(spec, kObjects);
    const std::string folder = std::filesystem::path(spec).filename().string();
    EXPECT_EQ(object.name, folder);
    EXPECT_EQ(object_name_of(spec, kObjects), folder);
    EXPECT_FALSE(object.convex_parts.empty()) << spec;
    // Five ship without their visual mesh: sensed through the collision parts, and told so.
    const bool has_visual = std::filesystem::exists(std::filesystem::path(kObjects) / spec /
                                                    "textured_simple_reoriented.obj");
    int visual_warnings = 0, inertia_warnings = 0;
    for (const std::string& warning : object.warnings) {
      visual_warnings += warning.find("sensed through its collision parts") != std::string::npos;
      inertia_warnings += warning.find("inertia") != std::string::npos;
    }
    EXPECT_EQ(visual_warnings, has_visual ? 0 : 1) << spec;
    sensed_through_parts += visual_warnings;
    // Every one gives 1e-3 kg·m² whatever its size: for the small ones (a 28 g brick as if a
    // 19 cm ring) a placeholder no such body can have, so their inertia comes from the parts.
    EXPECT_EQ(object.mass_properties.has_value(), inertia_warnings == 0) << spec;
    if (folder == "YcbFoamBrick" || folder == "YcbStrawberry") {
      EXPECT_EQ(inertia_warnings, 1);
    }
    if (folder == "YcbCrackerBox" || folder == "YcbChipsCan") {
      EXPECT_EQ(inertia_warnings, 0);
    }
  }
  EXPECT_EQ(sensed_through_parts, 5);
  // The visual mesh is what is sensed: the banana's scan has far more vertices than its hulls.
  const LoadedObject banana = load_object("ycb/YcbBanana", kObjects);
  std::size_t hull_vertices = 0;
  for (const Eigen::Matrix3Xf& part : banana.convex_parts) hull_vertices += part.cols();
  EXPECT_GT(static_cast<std::size_t>(banana.mesh.vertices.cols()), hull_vertices);
  // A model folder is itself; a folder without models is an error naming it.
  EXPECT_EQ(expand_object_set("ycb/YcbPear", kObjects), std::vector<std::string>{"ycb/YcbPear"});
  EXPECT_EQ(expand_object_set("hammer", kObjects), std::vector<std::string>{"hammer"});
  const std::string empty = ::testing::TempDir() + "/no_models";
  std::filesystem::create_directories(empty + "/sub");
  EXPECT_THROW(expand_object_set(empty, kObjects), std::runtime_error);
  std::filesystem::remove_all(empty);
}

}  // namespace
}  // namespace graspd
