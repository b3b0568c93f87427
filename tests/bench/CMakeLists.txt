# Benchmark programs: real work, printed figures, no assertions. Not run by ctest.
add_executable(bench_descriptors bench_descriptors.cpp)
add_dependencies(bench_descriptors graspd_pcl)
target_link_libraries(bench_descriptors PRIVATE graspd_core CLI11::CLI11)
target_compile_definitions(bench_descriptors PRIVATE GRASPD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(bench_descriptors PRIVATE ${GRASPD_WARNINGS})

find_package(PCL 1.12 REQUIRED COMPONENTS common kdtree)
add_executable(bench_search bench_search.cpp)
target_include_directories(bench_search SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_search PRIVATE ${PCL_DEFINITIONS}
  GRASPD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_link_libraries(bench_search PRIVATE graspd_core CLI11::CLI11 ${PCL_KDTREE_LIBRARIES}
  ${PCL_COMMON_LIBRARIES})
target_compile_options(bench_search PRIVATE ${GRASPD_WARNINGS})

add_executable(bench_grasps bench_grasps.cpp)
target_link_libraries(bench_grasps PRIVATE graspd_physics CLI11::CLI11)
target_compile_definitions(bench_grasps PRIVATE GRASPD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(bench_grasps PRIVATE ${GRASPD_WARNINGS})

add_executable(bench_plan bench_plan.cpp)
target_link_libraries(bench_plan PRIVATE graspd_experiment CLI11::CLI11)
target_compile_definitions(bench_plan PRIVATE GRASPD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(bench_plan PRIVATE ${GRASPD_WARNINGS})
