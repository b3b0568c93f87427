# Benchmark programs: real work, printed figures, no assertions. Not run by ctest.
add_executable(bench_descriptors bench_descriptors.cpp)
target_link_libraries(bench_descriptors PRIVATE graspd_core CLI11::CLI11)
target_compile_definitions(bench_descriptors PRIVATE GRASPD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(bench_descriptors PRIVATE ${GRASPD_WARNINGS})
