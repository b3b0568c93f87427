# core — geometry and descriptors: clouds, neighbour search, normals, smoothing, DCH and the PCL
# baselines. No sockets, no Bullet. PCL headers are visible only to the translation units of the
# private graspd_core_pcl object library (each costs ~20 s to compile). Clouds are read by our
# own PCD/PLY decoders: pcl_io would load VTK's ~60 shared libraries at every process start.
add_library(graspd_core_pcl OBJECT
  features/pcl_baselines.cpp
)
target_include_directories(graspd_core_pcl PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(graspd_core_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(graspd_core_pcl PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(graspd_core_pcl PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX)
target_compile_options(graspd_core_pcl PRIVATE ${GRASPD_WARNINGS})
set_target_properties(graspd_core_pcl PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(graspd_core
  common/huge_pages.cpp
  common/parallel.cpp
  geometry/point_cloud.cpp
  search/radius_grid.cpp
  search/knn_index.cpp
  filters/gaussian_smoothing.cpp
  features/descriptor.cpp
  features/normals.cpp
  features/reference_frame.cpp
  features/dch_params.cpp
  features/dch.cpp
  features/dch_kernel.cpp
  features/compute_descriptors.cpp
  sampling/grasp_point_sampling.cpp
  io/cloud_io.cpp
  io/pcd_format.cpp
  io/ply_format.cpp
  io/descriptor_writer.cpp
  $<TARGET_OBJECTS:graspd_core_pcl>
)
target_include_directories(graspd_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graspd_core
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE ${PCL_LIBRARIES})
target_compile_options(graspd_core PRIVATE ${GRASPD_WARNINGS})
# The descriptor loops are written for auto-vectorisation; -fno-math-errno and -fno-trapping-math let sqrt and guarded divisions vectorise
# (no -ffast-math: NaN handling and operation order must stay exact and reproducible).
set_source_files_properties(features/dch_kernel.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math")
