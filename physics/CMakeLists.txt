# physics — objects, Bullet worlds, the gripper, grasp trials, the depth sensor and sweeps.
# Depends on core; nothing here knows about sockets or learning (server/experiment/ builds the
# learning experiment on it).
find_package(assimp REQUIRED)
find_package(tinyxml2 REQUIRED)
# Debian's Bullet (single precision, built without BT_THREADSAFE: one world per thread).
find_package(Bullet REQUIRED)
add_library(graspd_bullet INTERFACE)
target_include_directories(graspd_bullet SYSTEM INTERFACE ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
target_link_libraries(graspd_bullet INTERFACE HACD BulletDynamics BulletCollision LinearMath)

add_library(graspd_physics
  objects/triangle_mesh.cpp
  objects/mesh_io.cpp
  objects/mesh_cleaning.cpp
  objects/primitives.cpp
  objects/gazebo_model.cpp
  objects/urdf_model.cpp
  objects/obj_parts.cpp
  objects/object_library.cpp
  objects/convex_decomposition.cpp
  sensing/depth_camera.cpp
  sensing/resting_capture.cpp
  simulation/bullet_world.cpp
  simulation/hull_shape.cpp
  simulation/grasp_attempt.cpp
  simulation/grasp_outcome_names.cpp
  simulation/gripper.cpp
  simulation/physics_params.cpp
  simulation/resting_poses.cpp
  sweeps/sweep.cpp
  sweeps/sweep_shard.cpp
  sweeps/paper_objects.cpp
  sweeps/paper_sweeps.cpp
)
graspd_layer_includes(graspd_physics physics)
target_link_libraries(graspd_physics PUBLIC graspd_core Eigen3::Eigen PRIVATE assimp::assimp tinyxml2::tinyxml2 graspd_bullet)
target_compile_options(graspd_physics PRIVATE ${GRASPD_WARNINGS})
# HullShape must round its dot products as Bullet's loop does (hull_shape.cpp): no fused
# multiply-adds. Outside the precompiled header, which is built without the flag and whose
# options GCC 12 lets override it: an AVX-512 trial of the scan compiled to vfmadd through it.
set_source_files_properties(simulation/hull_shape.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off
  SKIP_PRECOMPILE_HEADERS ON)
graspd_precompile_headers(graspd_physics <Eigen/Core> <Eigen/Geometry> <vector> <string>)
