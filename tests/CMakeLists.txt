# tests — GoogleTest suites (run by ctest) and benchmark programs (run by hand).
include(GoogleTest)

add_executable(core_tests
  core/test_cloud_io.cpp
  core/test_radius_grid.cpp
  core/test_normals.cpp
  core/test_dch_geometry.cpp
  core/test_dch_presets.cpp
  core/test_dch_parallel.cpp
  core/test_baselines.cpp
  core/test_bad_input.cpp
  core/test_fast_math.cpp
  core/test_descriptor_writer.cpp
)
target_link_libraries(core_tests PRIVATE graspd_core GTest::gtest_main)
target_include_directories(core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(core_tests PRIVATE GRASPD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(core_tests PRIVATE ${GRASPD_WARNINGS})
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)

if(GRASPD_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
