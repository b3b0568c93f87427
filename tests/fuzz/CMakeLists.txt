# tests/fuzz — libFuzzer targets for what a client or a file controls (one request line; PCD and
# PLY bytes; mesh files; URDF and SDF model files; shard manifests from other machines), and the
# sanitizer suite that runs them with the unit tests.
#
# Two roles. In a clang build with GRASPD_FUZZ (the sub-build below), the fuzz targets are
# defined, each compiled from the sources it exercises. In the normal build, the sanitizer suite
# is a sub-build of this same tree with clang, -fsanitize=address,undefined and GRASPD_FUZZ, in
# build/sanitize, built after everything else; ctest then runs each fuzzer for a bounded time on
# its seed corpus and regressions, and core_tests and proto_tests as built there.
if(GRASPD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRASPD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  find_package(assimp REQUIRED)
  set(core_io ${PROJECT_SOURCE_DIR}/core/io)
  set(objects ${PROJECT_SOURCE_DIR}/physics/objects)
  set(proto ${PROJECT_SOURCE_DIR}/proto)
  set(cloud_decoders ${core_io}/pcd_format.cpp ${core_io}/ply_format.cpp
    ${core_io}/binary_number.cpp ${core_io}/declared_points.cpp)
  # Sources are compiled into each target (not linked from the libraries) so that the code
  # under test carries libFuzzer's coverage instrumentation.
  add_executable(fuzz_request_line fuzz_request_line.cpp ${proto}/jsonrpc.cpp ${proto}/schema.cpp
    ${proto}/methods.cpp ${proto}/methods_server.cpp ${proto}/methods_objects.cpp
    ${proto}/methods_descriptors.cpp ${proto}/methods_jobs.cpp ${proto}/methods_models.cpp
    ${proto}/requests.cpp ${proto}/base64.cpp)
  target_include_directories(fuzz_request_line PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_request_line PRIVATE nlohmann_json::nlohmann_json)
  add_executable(fuzz_cloud_readers fuzz_cloud_readers.cpp ${cloud_decoders})
  target_include_directories(fuzz_cloud_readers PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_cloud_readers PRIVATE Eigen3::Eigen)
  add_executable(fuzz_mesh_reader fuzz_mesh_reader.cpp ${objects}/mesh_io.cpp
    ${objects}/mesh_cleaning.cpp ${objects}/triangle_mesh.cpp ${cloud_decoders}
    ${core_io}/cloud_io.cpp ${PROJECT_SOURCE_DIR}/core/geometry/point_cloud.cpp
    ${PROJECT_SOURCE_DIR}/core/common/child_process.cpp)
  target_include_directories(fuzz_mesh_reader PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_mesh_reader PRIVATE Eigen3::Eigen assimp::assimp)
  find_package(tinyxml2 REQUIRED)
  add_executable(fuzz_model_files fuzz_model_files.cpp ${objects}/gazebo_model.cpp
    ${objects}/urdf_model.cpp ${objects}/obj_parts.cpp ${objects}/primitives.cpp
    ${objects}/mesh_io.cpp ${objects}/mesh_cleaning.cpp ${objects}/triangle_mesh.cpp
    ${cloud_decoders} ${core_io}/cloud_io.cpp ${PROJECT_SOURCE_DIR}/core/geometry/point_cloud.cpp
    ${PROJECT_SOURCE_DIR}/core/common/child_process.cpp)
  target_include_directories(fuzz_model_files PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_model_files PRIVATE Eigen3::Eigen assimp::assimp tinyxml2::tinyxml2)
  set(experiment ${PROJECT_SOURCE_DIR}/server/experiment)
  add_executable(fuzz_shard_manifest fuzz_shard_manifest.cpp ${experiment}/shard_manifest.cpp
    ${experiment}/shard_files.cpp ${PROJECT_SOURCE_DIR}/core/common/confined_dir.cpp)
  target_include_directories(fuzz_shard_manifest PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_shard_manifest PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
  foreach(target fuzz_request_line fuzz_cloud_readers fuzz_mesh_reader fuzz_model_files
      fuzz_shard_manifest)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer ${GRASPD_WARNINGS})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
  return()
endif()

find_program(GRASPD_CLANGXX clang++)
option(GRASPD_SANITIZER_SUITE "Build and run the fuzzers and the ASan+UBSan tests" ON)
if(NOT GRASPD_SANITIZER_SUITE OR GRASPD_SANITIZE)
  return()
endif()
if(NOT GRASPD_CLANGXX)
  message(WARNING "no clang++: the fuzzers and the sanitizer tests are not built (setup.sh "
    "installs clang)")
  return()
endif()
find_program(GRASPD_CLANG clang REQUIRED)

include(ExternalProject)
set(sanitize_dir ${CMAKE_BINARY_DIR}/sanitize)
set(sanitized_targets fuzz_request_line fuzz_cloud_readers fuzz_mesh_reader fuzz_model_files
  fuzz_shard_manifest core_tests proto_tests)
set(build_targets)
foreach(target ${sanitized_targets})
  list(APPEND build_targets --target ${target})
endforeach()
ExternalProject_Add(sanitizer_suite
  SOURCE_DIR ${PROJECT_SOURCE_DIR}
  BINARY_DIR ${sanitize_dir}
  CMAKE_GENERATOR ${CMAKE_GENERATOR}
  CMAKE_ARGS -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=${GRASPD_CLANG}
    -DCMAKE_CXX_COMPILER=${GRASPD_CLANGXX} -DGRASPD_SANITIZE=address,undefined -DGRASPD_FUZZ=ON
    -DGRASPD_BUILD_BENCHMARKS=OFF -DGRASPD_THREE_DIR=${GRASPD_THREE_DIR}
  BUILD_COMMAND ${CMAKE_COMMAND} --build ${sanitize_dir} ${build_targets}
  INSTALL_COMMAND ""
  BUILD_ALWAYS ON
  # After the main build, so the two never compete for the cores.
  DEPENDS core_tests physics_tests experiment_tests daemon_tests server_tests proto_tests graspd
    graspctl)

set(sanitizer_env "ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1"
  "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1"
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
# Inputs per CI run: about 10–40 s each here; the mesh reader forks per input (assimp runs in a
# child process), hence fewer.
set(fuzz_runs_fuzz_request_line 30000)
set(fuzz_runs_fuzz_cloud_readers 30000)
set(fuzz_runs_fuzz_mesh_reader 2500)
set(fuzz_runs_fuzz_model_files 30000)
set(fuzz_runs_fuzz_shard_manifest 30000)
foreach(fuzzer fuzz_request_line fuzz_cloud_readers fuzz_mesh_reader fuzz_model_files
    fuzz_shard_manifest)
  add_test(NAME fuzz.${fuzzer}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh ${sanitize_dir}/tests/fuzz/${fuzzer}
      ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/artifacts ${fuzz_runs_${fuzzer}})
  set_tests_properties(fuzz.${fuzzer} PROPERTIES TIMEOUT 300 ENVIRONMENT "${sanitizer_env}")
endforeach()
# Four whole-cloud DCH tests take 40-180 s each under ASan on 2 cores; CI leaves them to
# sanitize_all.sh, which runs everything.
set(sanitized_filter_core_tests "-DchGeometry.EffectorFrameAlongMinusYEqualsTheGlobalPreset:\
Presets/DchThreads.*:DchKernel.FusedNineBinPathAgreesWithTheGenericPath")
set(sanitized_filter_proto_tests "*")
foreach(suite core_tests proto_tests)
  add_test(NAME sanitized.${suite} COMMAND ${sanitize_dir}/tests/${suite} --gtest_brief=1
    --gtest_filter=${sanitized_filter_${suite}})
  set_tests_properties(sanitized.${suite} PROPERTIES TIMEOUT 900 ENVIRONMENT "${sanitizer_env}")
endforeach()
