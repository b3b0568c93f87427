# tests — GoogleTest suites (run by ctest) and benchmark programs (run by hand).
include(GoogleTest)

# The cloud-I/O test uses PCL's reader and writers as the reference for ours: the only test
# translation unit that sees PCL headers (and the only place pcl_io is linked).
find_package(PCL 1.12 REQUIRED COMPONENTS common io)
add_library(core_tests_pcl OBJECT core/test_cloud_io.cpp)
graspd_layer_includes(core_tests_pcl core)
target_include_directories(core_tests_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(core_tests_pcl PRIVATE ${PCL_DEFINITIONS}
  GRASPD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_link_libraries(core_tests_pcl PRIVATE Eigen3::Eigen GTest::gtest)
target_compile_options(core_tests_pcl PRIVATE ${GRASPD_WARNINGS})

add_executable(core_tests
  core/test_radius_grid.cpp
  core/test_normals.cpp
  core/test_dch_geometry.cpp
  core/test_dch_presets.cpp
  core/test_param_table.cpp
  core/test_dch_parallel.cpp
  core/test_dch_shares.cpp
  core/test_baselines.cpp
  core/test_missing_normals.cpp
  core/test_bad_input.cpp
  core/test_fast_math.cpp
  core/test_descriptor_writer.cpp
  core/test_grasp_point_sampling.cpp core/test_label_grasp_points.cpp
  core/test_learning.cpp
  core/test_confined_dir.cpp
  core/test_support_plane.cpp
  $<TARGET_OBJECTS:core_tests_pcl>
)
target_link_libraries(core_tests PRIVATE graspd_core graspd_learning GTest::gtest_main ${PCL_IO_LIBRARIES}
  ${PCL_COMMON_LIBRARIES})
target_include_directories(core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core)
target_compile_definitions(core_tests PRIVATE GRASPD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(core_tests PRIVATE ${GRASPD_WARNINGS})
graspd_precompile_headers(core_tests <gtest/gtest.h> <Eigen/Core>)
add_dependencies(core_tests graspd_pcl)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)

if(GRASPD_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The graspd binary driven as a user drives it.
add_executable(server_tests server/test_describe_cli.cpp server/test_experiment_cli.cpp
  server/test_shard_cli.cpp server/test_benchmark_cli.cpp server/test_execute_cli.cpp)
target_link_libraries(server_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json
  graspd_experiment)
target_compile_definitions(server_tests PRIVATE GRASPD_BINARY="$<TARGET_FILE:graspd>"
  GRASPD_DATA_DIR="${PROJECT_SOURCE_DIR}/data" GRASPD_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
target_compile_options(server_tests PRIVATE ${GRASPD_WARNINGS})
graspd_precompile_headers(server_tests <gtest/gtest.h> <nlohmann/json.hpp>)
add_dependencies(server_tests graspd)
gtest_discover_tests(server_tests DISCOVERY_TIMEOUT 60)

add_executable(physics_tests physics/test_objects.cpp physics/test_urdf.cpp physics/test_depth_camera.cpp
  physics/test_convex_decomposition.cpp physics/test_grasp_attempt.cpp
  physics/test_grasp_outcomes.cpp physics/test_physics_params.cpp physics/test_paper_objects.cpp
  physics/test_sweep.cpp physics/test_hull_shape.cpp
  physics/test_gripper.cpp physics/test_resting_poses.cpp physics/test_resting_capture.cpp)
target_link_libraries(physics_tests PRIVATE graspd_physics graspd_bullet GTest::gtest_main)
target_compile_definitions(physics_tests PRIVATE GRASPD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(physics_tests PRIVATE ${GRASPD_WARNINGS})
graspd_precompile_headers(physics_tests <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>)
gtest_discover_tests(physics_tests DISCOVERY_TIMEOUT 60)

# The experiment layer: features per attempt, the experiments, the sharded searches.
add_executable(experiment_tests experiment/test_experiment.cpp experiment/test_grasp_planners.cpp
  experiment/test_frame_planning.cpp experiment/test_grasp_record_json.cpp)
target_link_libraries(experiment_tests PRIVATE graspd_experiment GTest::gtest_main)
target_compile_options(experiment_tests PRIVATE ${GRASPD_WARNINGS})
graspd_precompile_headers(experiment_tests <gtest/gtest.h> <Eigen/Core>)
gtest_discover_tests(experiment_tests DISCOVERY_TIMEOUT 60)

# The daemon driven over its sockets: every method, hostile input, crash and restart, load, a
# full disk (the store is opened directly for its integrity check).
find_package(SQLite3 REQUIRED)
add_executable(daemon_tests daemon/server_process.cpp daemon/test_methods.cpp
  daemon/test_methods_jobs.cpp daemon/test_graspctl.cpp daemon/test_hostile.cpp
  daemon/test_output_files.cpp daemon/test_resume.cpp daemon/test_protocol_doc.cpp
  daemon/test_storage.cpp daemon/test_connections.cpp daemon/test_experiment_job.cpp
  daemon/test_reports.cpp daemon/test_hostile_files.cpp daemon/test_benchmark_job.cpp)
target_link_libraries(daemon_tests PRIVATE graspd_client graspd_daemon GTest::gtest_main SQLite::SQLite3)
target_compile_definitions(daemon_tests PRIVATE GRASPD_BINARY="$<TARGET_FILE:graspd>"
  GRASPCTL_BINARY="$<TARGET_FILE:graspctl>" GRASPD_LOAD_BINARY="$<TARGET_FILE:graspd-load>"
  GRASPD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(daemon_tests PRIVATE ${GRASPD_WARNINGS})
graspd_precompile_headers(daemon_tests <gtest/gtest.h> <nlohmann/json.hpp>)
add_dependencies(daemon_tests graspd graspctl graspd-load)
# A sanitized build (tests/fuzz/sanitize_all.sh) runs the server several times slower.
if(GRASPD_SANITIZE)
  set(graspd_daemon_test_timeout_s 1800)
  set(graspd_python_test_timeout_s 3600)
else()
  set(graspd_daemon_test_timeout_s 300)
  set(graspd_python_test_timeout_s 600)
endif()
gtest_discover_tests(daemon_tests DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${graspd_daemon_test_timeout_s})

add_executable(proto_tests proto/test_proto.cpp)
target_link_libraries(proto_tests PRIVATE graspd_proto GTest::gtest_main)
target_compile_options(proto_tests PRIVATE ${GRASPD_WARNINGS})
gtest_discover_tests(proto_tests DISCOVERY_TIMEOUT 60)

# The Python client against a live server. Debian's interpreter first (setup.sh installs it
# with NumPy), so that the NumPy path is exercised; any python3 otherwise.
find_program(GRASPD_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GRASPD_PYTHON)
  find_program(GRASPD_PYTHON python3 REQUIRED)
endif()
# The describe tests read .npz files back with NumPy, as a user does.
target_compile_definitions(server_tests PRIVATE GRASPD_PYTHON="${GRASPD_PYTHON}")
add_test(NAME python_client
  COMMAND ${GRASPD_PYTHON} -m unittest discover -s ${PROJECT_SOURCE_DIR}/clients/python/tests -v)
set_tests_properties(python_client PROPERTIES TIMEOUT ${graspd_python_test_timeout_s}
  ENVIRONMENT "GRASPD_BINARY=$<TARGET_FILE:graspd>")

# Sharded runs on a real single-machine Slurm cluster (skipped, with the reason, without Slurm).
add_test(NAME slurm_cluster COMMAND ${PROJECT_SOURCE_DIR}/tests/slurm/slurm_cluster.sh
  $<TARGET_FILE:graspd> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_cluster PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 PROCESSORS 2)

# The Kubernetes manifests' command lines, run locally index by index (docker/k8s).
add_test(NAME k8s_manifests COMMAND ${GRASPD_PYTHON} ${PROJECT_SOURCE_DIR}/tests/k8s/manifests.py
  $<TARGET_FILE:graspd> ${PROJECT_SOURCE_DIR})
set_tests_properties(k8s_manifests PROPERTIES TIMEOUT 300 PROCESSORS 2)

# The fuzzers, and the ASan+UBSan suite (a clang sub-build of this tree) that runs them.
add_subdirectory(fuzz)

# The vector paths change no bit: DCH digests from graspd_core (the AVX-512 or AVX2 clones and
# compaction, whichever the processor has), and from the same sources built for AVX2 only
# (GRASPD_FORCE_AVX2: on an AVX-512 processor the AVX2 clones are otherwise never run), equal
# those of the same sources built for baseline x86-64 only.
set(graspd_dch_sources common/huge_pages.cpp common/parallel.cpp geometry/point_cloud.cpp
  search/radius_grid.cpp features/descriptor.cpp features/reference_frame.cpp
  features/dch_params.cpp features/dch.cpp features/dch_kernel.cpp
  features/dch_neighbours.cpp)
list(TRANSFORM graspd_dch_sources PREPEND ${PROJECT_SOURCE_DIR}/core/)
set_source_files_properties(${PROJECT_SOURCE_DIR}/core/features/dch_kernel.cpp
  ${PROJECT_SOURCE_DIR}/core/features/dch_neighbours.cpp PROPERTIES
  COMPILE_OPTIONS "${GRASPD_KERNEL_OPTIONS}")
add_executable(dch_digest core/dch_digest.cpp)
target_link_libraries(dch_digest PRIVATE graspd_core)
foreach(variant baseline avx2)
  add_library(graspd_dch_${variant} STATIC ${graspd_dch_sources})
  graspd_layer_includes(graspd_dch_${variant} core)
  target_link_libraries(graspd_dch_${variant} PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
  add_executable(dch_digest_${variant} core/dch_digest.cpp)
  target_link_libraries(dch_digest_${variant} PRIVATE graspd_dch_${variant})
endforeach()
target_compile_definitions(graspd_dch_baseline PRIVATE GRASPD_BASELINE_ONLY)
target_compile_definitions(graspd_dch_avx2 PRIVATE GRASPD_FORCE_AVX2)
target_compile_definitions(dch_digest_avx2 PRIVATE GRASPD_FORCE_AVX2)
foreach(target dch_digest dch_digest_baseline dch_digest_avx2)
  target_compile_options(${target} PRIVATE ${GRASPD_WARNINGS})
endforeach()
add_test(NAME dch_vector_paths_bit_identical
  COMMAND sh -c "test \"$($<TARGET_FILE:dch_digest>)\" = \"$($<TARGET_FILE:dch_digest_baseline>)\"")
# Skipped (77) on a processor without AVX2.
add_test(NAME dch_avx2_paths_bit_identical
  COMMAND sh -c "a=$($<TARGET_FILE:dch_digest_avx2>) || exit $?; test \"$a\" = \"$($<TARGET_FILE:dch_digest_baseline>)\"")
set_tests_properties(dch_avx2_paths_bit_identical PROPERTIES SKIP_RETURN_CODE 77)

# `pip install clients/python` into a fresh virtual environment, and an example run from it.
add_test(NAME python_install
  COMMAND ${PROJECT_SOURCE_DIR}/tests/python_install.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
    ${GRASPD_PYTHON})
set_tests_properties(python_install PROPERTIES TIMEOUT 300)

# Every graspd and graspctl command line in the READMEs parses (GRASPD_CHECK_ONLY=1).
add_test(NAME readme_commands COMMAND ${GRASPD_PYTHON} ${PROJECT_SOURCE_DIR}/tests/readme_commands.py
  $<TARGET_FILE:graspd> $<TARGET_FILE:graspctl> ${PROJECT_SOURCE_DIR})
set_tests_properties(readme_commands PROPERTIES TIMEOUT 300)

# Includes are project-rooted and point down the layers (core ← physics ← server; clients speak
# only proto).
add_test(NAME layering COMMAND ${PROJECT_SOURCE_DIR}/tests/layering.sh ${PROJECT_SOURCE_DIR})

# Another project builds against the installed graspd with find_package(graspd).
add_test(NAME cmake_consumer
  COMMAND ${PROJECT_SOURCE_DIR}/tests/cmake_consumer.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(cmake_consumer PROPERTIES TIMEOUT 300)

# `cmake --install` gives the container image's layout, and the installed programs use it.
add_test(NAME install_layout
  COMMAND ${PROJECT_SOURCE_DIR}/tests/install_layout.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_layout PROPERTIES TIMEOUT 300)
if(TARGET graspd_engine)
  set_tests_properties(install_layout PROPERTIES ENVIRONMENT "GRASPD_PYTHON=${GRASPD_PYTHON}")
endif()

# The build itself refuses an include that runs back up a layer (graspd_layer_includes in the
# top-level CMakeLists.txt): the same file does not compile with the core layer's include root
# and compiles with the server's. Built on demand, not with the rest.
add_library(layering_probe_core OBJECT EXCLUDE_FROM_ALL layering/upward_include.cpp)
target_link_libraries(layering_probe_core PRIVATE graspd_core)
add_library(layering_probe_experiment OBJECT EXCLUDE_FROM_ALL layering/upward_include.cpp)
target_link_libraries(layering_probe_experiment PRIVATE graspd_experiment)
add_library(layering_probe_server OBJECT EXCLUDE_FROM_ALL layering/upward_include.cpp)
target_link_libraries(layering_probe_server PRIVATE graspd_daemon)
add_test(NAME build_refuses_upward_include
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layering_probe_core)
set_tests_properties(build_refuses_upward_include PROPERTIES
  PASS_REGULAR_EXPRESSION "server/daemon/config.h: No such file or directory"
  RESOURCE_LOCK build_tree)
# The experiment layer sits below the daemon inside server/: it does not see the daemon either.
add_test(NAME build_refuses_daemon_include_in_experiment
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layering_probe_experiment)
set_tests_properties(build_refuses_daemon_include_in_experiment PROPERTIES
  PASS_REGULAR_EXPRESSION "server/daemon/config.h: No such file or directory"
  RESOURCE_LOCK build_tree)
add_test(NAME build_allows_downward_include
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layering_probe_server)
set_tests_properties(build_allows_downward_include PROPERTIES RESOURCE_LOCK build_tree)

# graspd_engine, the in-process Python module, against the server's descriptor.compute.
if(TARGET graspd_engine)
  add_test(NAME python_engine_module
    COMMAND ${GRASPD_PYTHON} ${PROJECT_SOURCE_DIR}/tests/core/python/test_engine_module.py -v)
  set_tests_properties(python_engine_module PROPERTIES TIMEOUT ${graspd_python_test_timeout_s}
    ENVIRONMENT "GRASPD_ENGINE_DIR=$<TARGET_FILE_DIR:graspd_engine>;GRASPD_BINARY=$<TARGET_FILE:graspd>;GRASPD_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
