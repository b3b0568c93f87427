# core — geometry and descriptors: clouds, neighbour search, normals, smoothing, DCH, grasp-point
# sampling and the PCL baselines. No sockets, no Bullet. PCL lives only in the graspd_pcl plug-in
# module (features/pcl_baselines.cpp), loaded with dlopen when a baseline is first used: PCL's
# BIND_NOW libraries would otherwise add ~60 ms to every process start. Clouds are read by our
# own PCD/PLY decoders for the same reason (pcl_io would also load VTK).
add_library(graspd_core
  common/huge_pages.cpp
  common/param_table.cpp
  common/child_process.cpp
  common/confined_dir.cpp
  common/sha256.cpp
  common/parallel.cpp
  geometry/point_cloud.cpp
  search/radius_grid.cpp
  search/knn_index.cpp
  search/neighbour_counts.cpp
  filters/gaussian_smoothing.cpp
  filters/support_plane.cpp
  features/descriptor.cpp
  features/normals.cpp
  features/reference_frame.cpp
  features/dch_params.cpp
  features/dch_fields.cpp
  features/dch.cpp
  features/dch_kernel.cpp
  features/dch_neighbours.cpp
  features/compute_descriptors.cpp
  features/baselines.cpp
  sampling/grasp_point_sampling.cpp
  sampling/voxel_sampling.cpp
  sampling/kmeans.cpp
  sampling/dbscan.cpp
  sampling/label_grasp_points.cpp
  io/binary_number.cpp
  io/declared_points.cpp
  io/cloud_io.cpp
  io/pcd_format.cpp
  io/ply_format.cpp
  io/descriptor_writer.cpp
  io/npz_writer.cpp
)
graspd_layer_includes(graspd_core core)
target_include_directories(graspd_core PUBLIC $<INSTALL_INTERFACE:include/graspd>)
target_link_libraries(graspd_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(graspd_core PRIVATE ${GRASPD_WARNINGS})
# Linked into the plug-in module too, so it must be position independent.
set_target_properties(graspd_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The descriptor loops (GRASPD_KERNEL_OPTIONS: see the top-level CMakeLists.txt). Every file
# that uses GRASPD_VECTOR_CLONES (core/common/fast_math.h) belongs in this list.
set_source_files_properties(features/dch_kernel.cpp features/dch_neighbours.cpp PROPERTIES
  COMPILE_OPTIONS "${GRASPD_KERNEL_OPTIONS}" SKIP_PRECOMPILE_HEADERS ON)
graspd_precompile_headers(graspd_core <Eigen/Core> <vector> <string>)

add_library(graspd_pcl MODULE features/pcl_baselines.cpp)
target_include_directories(graspd_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(graspd_pcl PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(graspd_pcl PRIVATE graspd_core ${PCL_LIBRARIES})
target_compile_options(graspd_pcl PRIVATE ${GRASPD_WARNINGS})
set_target_properties(graspd_pcl PROPERTIES CXX_VISIBILITY_PRESET hidden PREFIX "lib")
install(TARGETS graspd_pcl LIBRARY DESTINATION lib/graspd)
set_source_files_properties(features/baselines.cpp PROPERTIES
  COMPILE_DEFINITIONS "GRASPD_PCL_MODULE_PATH=\"$<TARGET_FILE:graspd_pcl>\"")

# core/learning — the grasp classifier: libsvm's C-SVC, cross-validation and ROC. Its own
# library, so that only the programs that learn link libsvm.
find_path(LIBSVM_INCLUDE_DIR libsvm/svm.h REQUIRED)
find_library(LIBSVM_LIBRARY svm REQUIRED)
add_library(graspd_learning
  learning/labelled_set.cpp
  learning/feature_scaling.cpp
  learning/svm_classifier.cpp
  learning/group_folds.cpp
  learning/grid_search.cpp
  learning/roc.cpp
)
graspd_layer_includes(graspd_learning core)
target_include_directories(graspd_learning PUBLIC $<INSTALL_INTERFACE:include/graspd>)
target_include_directories(graspd_learning SYSTEM PRIVATE ${LIBSVM_INCLUDE_DIR})
target_link_libraries(graspd_learning PUBLIC graspd_core PRIVATE ${LIBSVM_LIBRARY})
target_compile_options(graspd_learning PRIVATE ${GRASPD_WARNINGS})

# The installed library for other projects: find_package(graspd) gives graspd::core and
# graspd::learning (static, with the headers under include/graspd, included as
# "core/features/dch.h"); graspdConfig.cmake finds their Eigen and OpenMP.
# tests/cmake_consumer.sh builds a small project against an installed copy.
set_target_properties(graspd_core PROPERTIES EXPORT_NAME core)
set_target_properties(graspd_learning PROPERTIES EXPORT_NAME learning)
install(TARGETS graspd_core graspd_learning EXPORT graspdTargets
  ARCHIVE DESTINATION lib)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION include/graspd/core
  FILES_MATCHING PATTERN "*.h"
  # Private to their .cpp files: the file decoders, the DCH inner loops, the plug-in's table.
  PATTERN "cloud_formats.h" EXCLUDE PATTERN "dch_kernel.h" EXCLUDE
  PATTERN "pcl_baseline_table.h" EXCLUDE)
install(EXPORT graspdTargets NAMESPACE graspd:: DESTINATION lib/cmake/graspd)
include(CMakePackageConfigHelpers)
set(GRASPD_PCL_MODULE_INSTALL lib/graspd/libgraspd_pcl.so)  # where graspd_pcl is installed
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/graspdConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/graspdConfig.cmake INSTALL_DESTINATION lib/cmake/graspd
  PATH_VARS GRASPD_PCL_MODULE_INSTALL)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/graspdConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/graspdConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/graspdConfigVersion.cmake DESTINATION lib/cmake/graspd)

# Not in a sanitized build: Python would have to preload the sanitizer's runtime to load it.
if(GRASPD_SANITIZE)
  set(graspd_python_module_default OFF)
else()
  set(graspd_python_module_default ON)
endif()
option(GRASPD_PYTHON_MODULE "Build graspd_engine, the descriptor engine as a Python module"
  ${graspd_python_module_default})
if(GRASPD_PYTHON_MODULE)
  add_subdirectory(python)
endif()
