// Object loading: the Gazebo models' sizes against data/objects/SOURCES.md (within 1 mm), mesh
// cleaning on the drill's sliver and the hammer's doubled faces, primitives, SDF details and
// bad input.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "physics/objects/gazebo_model.h"
#include "physics/objects/mesh_cleaning.h"
#include "physics/objects/mesh_io.h"
#include "physics/objects/object_library.h"
#include "physics/objects/primitives.h"

namespace graspd {
namespace {

const std::string kObjects = GRASPD_DATA_DIR "/objects";
constexpr float kMillimetre = 0.001f;

void expect_box(const AxisAlignedBox& box, const Eigen::Vector3f& min, const Eigen::Vector3f& max) {
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(box.min[a], min[a], kMillimetre) << "min axis " << a;
    EXPECT_NEAR(box.max[a], max[a], kMillimetre) << "max axis " << a;
  }
}

TEST(Objects, DrillStlAndColladaAgreeWithSources) {
  const TriangleMesh stl = load_mesh(kObjects + "/cordless_drill/meshes/cordless_drill.stl");
  EXPECT_EQ(stl.triangle_count(), 1126u);
  expect_box(measure(stl).bounds, {-0.1437f, -0.1058f, 0.0921f}, {0.0377f, 0.1262f, 0.3466f});
  // The DAE is in millimetres (<unit meter="0.001">) with a Y_UP label that Gazebo ignores.
  const TriangleMesh dae = load_mesh(kObjects + "/cordless_drill/meshes/cordless_drill.dae");
  EXPECT_EQ(dae.triangle_count(), 1126u);
  expect_box(measure(dae).bounds, {-0.1437f, -0.1058f, 0.0921f}, {0.0377f, 0.1262f, 0.3466f});
}

TEST(Objects, DrillModelStandsOnItsBattery) {
  const GazeboModel drill = read_gazebo_model(kObjects + "/cordless_drill");
  EXPECT_EQ(drill.name, "drill");
  EXPECT_FALSE(drill.is_static);
  ASSERT_TRUE(drill.mass_kg.has_value());
  EXPECT_DOUBLE_EQ(*drill.mass_kg, 1.50251902);
  EXPECT_NEAR(drill.inertia_kgm2(0, 0), 0.01331127, 1e-9);
  EXPECT_NEAR(drill.inertia_kgm2(1, 2), 0.00088073, 1e-9);
  EXPECT_NEAR(drill.inertial_pose.translation.z(), 0.13254f, 1e-6f);
  ASSERT_EQ(drill.collisions.size(), 1u);
  EXPECT_EQ(drill.collisions[0].kind, GeometryKind::mesh);
  EXPECT_DOUBLE_EQ(drill.collisions[0].mu, 1.0);  // no <friction>: the SDF default
  MeshCleaningReport report;
  const TriangleMesh cleaned = clean_mesh(collision_mesh(drill), {}, &report);
  const MeshMeasurements m = measure(cleaned);
  expect_box(m.bounds, {-0.1437f, -0.1058f, 0.0021f}, {0.0377f, 0.1262f, 0.2566f});
  // The 4-triangle sliver is gone; the body is closed with the volume SOURCES.md gives.
  EXPECT_EQ(report.dropped_components, 1u);
  EXPECT_EQ(report.dropped_component_faces + report.degenerate_faces, 4u);
  EXPECT_EQ(cleaned.triangle_count(), 1122u);
  EXPECT_EQ(m.components, 1u);
  EXPECT_TRUE(m.closed);
  EXPECT_NEAR(m.volume_m3, 1.616e-3, 0.002e-3);
}

TEST(Objects, HammerIsInInchesLiesFlatAndLosesItsDoubledFaces) {
  const GazeboModel hammer = read_gazebo_model(kObjects + "/hammer");
  EXPECT_TRUE(hammer.is_static);
  EXPECT_FALSE(hammer.mass_kg.has_value());
  const TriangleMesh raw = collision_mesh(hammer);
  EXPECT_EQ(raw.triangle_count(), 4550u);
  expect_box(measure(raw).bounds, {-0.0582f, -0.2368f, -0.0168f}, {0.0753f, 0.0980f, 0.0168f});
  MeshCleaningReport report;
  const TriangleMesh cleaned = clean_mesh(raw, {}, &report);
  // SOURCES.md counts 1291 doubled faces; welding at 1e-7 m finds a couple more.
  EXPECT_GE(report.duplicate_faces, 1291u);
  EXPECT_LE(report.duplicate_faces, 1295u);
  EXPECT_EQ(cleaned.triangle_count(), 4550u - report.duplicate_faces - report.degenerate_faces -
                                          report.dropped_component_faces);
  const MeshMeasurements m = measure(cleaned);
  EXPECT_LE(m.non_manifold_edges, 2u);
  EXPECT_FALSE(m.closed);  // still open: 325 boundary edges in SOURCES.md
  EXPECT_NEAR(static_cast<double>(m.boundary_edges), 325.0, 10.0);
  expect_box(measure(cleaned).bounds, {-0.0582f, -0.2368f, -0.0168f}, {0.0753f, 0.0980f, 0.0168f});
}

TEST(Objects, HammerOverrideMakesItDynamic) {
  GazeboModel hammer = read_gazebo_model(kObjects + "/hammer");
  apply_overrides(hammer, {.is_static = false, .mass_kg = 0.7, .friction = 0.8});
  EXPECT_FALSE(hammer.is_static);
  EXPECT_DOUBLE_EQ(*hammer.mass_kg, 0.7);
  EXPECT_DOUBLE_EQ(hammer.collisions[0].mu2, 0.8);
  EXPECT_THROW(apply_overrides(hammer, {.is_static = {}, .mass_kg = -1.0, .friction = {}}),
               std::invalid_argument);
  EXPECT_THROW(apply_overrides(hammer, {.is_static = {}, .mass_kg = {}, .friction = std::nan("")}),
               std::invalid_argument);
}

TEST(Objects, CokeCanIsARealCan) {
  const GazeboModel can = read_gazebo_model(kObjects + "/coke_can");
  const MeshMeasurements m = measure(clean_mesh(collision_mesh(can)));
  expect_box(m.bounds, {-0.0341f, -0.0342f, 0.0025f}, {0.0329f, 0.0328f, 0.1264f});
  EXPECT_DOUBLE_EQ(can.collisions[0].mu, 1.0);
}

TEST(Objects, TableIsBoxAndFourLegs) {
  const GazeboModel table = read_gazebo_model(kObjects + "/table");
  EXPECT_TRUE(table.is_static);
  ASSERT_EQ(table.collisions.size(), 5u);
  EXPECT_EQ(table.collisions[0].kind, GeometryKind::box);
  EXPECT_DOUBLE_EQ(table.collisions[0].mu, 0.6);
  EXPECT_EQ(table.collisions[1].kind, GeometryKind::cylinder);
  expect_box(measure(collision_mesh(table)).bounds, {-0.75f, -0.4f, 0.0f}, {0.75f, 0.4f, 1.015f});
}

TEST(Objects, PrimitivesAreClosedWithTheRightVolume) {
  const MeshMeasurements box = measure(box_mesh({0.1f, 0.2f, 0.3f}));
  EXPECT_TRUE(box.closed);
  EXPECT_NEAR(box.volume_m3, 0.006, 1e-9);
  const MeshMeasurements cylinder = measure(cylinder_mesh(0.05f, 0.2f, 256));
  EXPECT_TRUE(cylinder.closed);
  EXPECT_NEAR(cylinder.volume_m3, M_PI * 0.05 * 0.05 * 0.2, 2e-6);
  const MeshMeasurements sphere = measure(sphere_mesh(0.1f, 4));
  EXPECT_TRUE(sphere.closed);
  EXPECT_NEAR(sphere.volume_m3, 4.0 / 3.0 * M_PI * 1e-3, 2e-5);
  EXPECT_THROW(box_mesh({0.1f, 0.0f, 0.1f}), std::invalid_argument);
  EXPECT_THROW(cylinder_mesh(-1.0f, 0.1f), std::invalid_argument);
  EXPECT_THROW(sphere_mesh(std::nanf("")), std::invalid_argument);
}

TEST(Objects, PlyAndObjMeshesLoadInMetres) {
  const std::string dir = testing::TempDir();
  // The same tetrahedron, 0.1 m along each axis, in both formats.
  std::ofstream(dir + "/tetra.ply") << "ply\nformat ascii 1.0\nelement vertex 4\n"
                                       "property float x\nproperty float y\nproperty float z\n"
                                       "element face 4\nproperty list uchar int vertex_indices\n"
                                       "end_header\n0 0 0\n0.1 0 0\n0 0.1 0\n0 0 0.1\n"
                                       "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  std::ofstream(dir + "/tetra.obj") << "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\n"
                                       "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  for (const char* name : {"/tetra.ply", "/tetra.obj"}) {
    SCOPED_TRACE(name);
    const MeshMeasurements m = measure(clean_mesh(load_mesh(dir + name)));
    EXPECT_TRUE(m.closed);
    EXPECT_NEAR(m.volume_m3, 0.001 / 6.0, 1e-9);  // outward winding: positive volume
    expect_box(m.bounds, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  }
}

TEST(Objects, SdfPoseIsRollPitchYaw) {
  const RigidPose p = parse_sdf_pose("1 2 3 0 0 1.5707963267948966");
  EXPECT_TRUE(p.translation.isApprox(Eigen::Vector3f(1, 2, 3)));
  EXPECT_TRUE((p.rotation * Eigen::Vector3f::UnitX()).isApprox(Eigen::Vector3f::UnitY(), 1e-6f));
  EXPECT_THROW(parse_sdf_pose("1 2 3"), std::runtime_error);
}

TEST(Objects, BadMeshesAndModelsAreClearErrors) {
  const std::string dir = testing::TempDir();
  EXPECT_THROW(load_mesh(dir + "/missing.stl"), std::runtime_error);
  std::ofstream(dir + "/empty.stl").close();
  EXPECT_THROW(load_mesh(dir + "/empty.stl"), std::runtime_error);
  std::ofstream(dir + "/garbage.obj") << "this is not a mesh\n";
  EXPECT_THROW(load_mesh(dir + "/garbage.obj"), std::runtime_error);
  // A face naming a vertex the file does not have: assimp's OBJ importer refuses it, its PLY
  // importer passes it through, and graspd's check catches it.
  std::ofstream(dir + "/bad_index.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n";
  EXPECT_THROW(load_mesh(dir + "/bad_index.obj"), std::runtime_error);
  std::ofstream(dir + "/bad_index.ply")
      << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
         "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n";
  try {
    load_mesh(dir + "/bad_index.ply");
    ADD_FAILURE() << "a face past the vertex list was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("naming vertex 3 of 3"), std::string::npos) << e.what();
  }
  // A face whose vertex count is binary junk fails an assertion inside assimp, which would call
  // abort(); graspd turns it into an error (physics/objects/mesh_io.cpp).
  std::ofstream(dir + "/asserts.ply", std::ios::binary)
      << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
         "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
         "end_header\n0 0 0\n0.05 0 0\n0 0.05 0\n0 0 0.05\n3 0 2 1\n3 0 1 3\n"
      << std::string("\x01\0\0\0\0\0\0M3\0\0\0\0\0\0\0\0 1 2 3\n", 24);
  try {
    load_mesh(dir + "/asserts.ply");
    ADD_FAILURE() << "assimp's failed assertion was not reported";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("internal check"), std::string::npos) << e.what();
  }
  // Files that crash assimp itself (SIGBUS; tests/fuzz/regressions keeps them): the import runs
  // in a child process, so this process gets an error and lives on. The regression files start
  // with the fuzzer's extension byte.
  const std::string regressions = std::string(GRASPD_DATA_DIR) + "/../tests/fuzz/regressions/";
  std::ifstream crash(regressions + "fuzz_mesh_reader/ply_crashes_assimp_sigbus", std::ios::binary);
  ASSERT_TRUE(crash);
  const std::string crash_bytes((std::istreambuf_iterator<char>(crash)), {});
  std::ofstream(dir + "/crashes_assimp.ply", std::ios::binary) << crash_bytes.substr(1);
  EXPECT_THROW(load_mesh(dir + "/crashes_assimp.ply"), std::runtime_error);
  // assimp's PLY importer loops forever on this header (tests/fuzz found it); ours refuses it.
  std::ofstream(dir + "/hangs_assimp.ply", std::ios::binary)
      << "ply\nformat ascii 1.0\nelement vertehar int vertex_indices\n"
      << std::string(72, '\xff') << "end_header\n0 0 0\n0.05 0 0\n0 0.05 0\n0 0 0.05\n3 0 2 1\n";
  try {
    load_mesh(dir + "/hangs_assimp.ply");
    ADD_FAILURE() << "a malformed PLY header was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot load mesh"), std::string::npos) << e.what();
  }
  // A mesh of only degenerate (zero-area) triangles has nothing left after cleaning.
  std::ofstream(dir + "/flat.obj") << "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n";
  EXPECT_THROW(clean_mesh(load_mesh(dir + "/flat.obj")), std::runtime_error);
  std::ofstream(dir + "/bad.sdf") << "<sdf><model name='x'><link name='l'/></model></sdf>";
  try {
    read_gazebo_model(dir + "/bad.sdf");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no <collision>"), std::string::npos) << e.what();
  }
  std::ofstream(dir + "/missing_mesh.sdf")
      << "<sdf><model name='x'><link name='l'><collision name='c'><geometry><mesh>"
         "<uri>model://nothing/here.stl</uri></mesh></geometry></collision></link></model></sdf>";
  EXPECT_THROW(read_gazebo_model(dir + "/missing_mesh.sdf"), std::runtime_error);
  // A 10 km cube (a mesh exported in millimetres but read as metres, ×1000 more) and a flat
  // square: absurd scale, no volume.
  std::ofstream(dir + "/huge.obj") << "v 0 0 0\nv 10000 0 0\nv 0 10000 0\nv 0 0 10000\n"
                                      "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  try {
    load_object(dir + "/huge.obj", kObjects);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("absurd scale"), std::string::npos) << e.what();
  }
  std::ofstream(dir + "/square.obj")
      << "v 0 0 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0 0.1 0\nf 1 2 3\nf 1 3 4\n";
  EXPECT_THROW(load_object(dir + "/square.obj", kObjects), std::runtime_error);
  std::ofstream(dir + "/nan.obj") << "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_THROW(load_object(dir + "/nan.obj", kObjects), std::runtime_error);
  EXPECT_THROW(load_object("teapot", kObjects), std::runtime_error);
}

}  // namespace
}  // namespace graspd
