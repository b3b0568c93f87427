# tests/fuzz — libFuzzer targets for what a client or a file controls (one request line; PCD and
# PLY bytes; mesh files; URDF and SDF model files; shard manifests from other machines), and the
# sanitizer suite that runs them with the unit tests.
#
# Two roles. In a clang build with GRASPD_FUZZ (the sub-build below), the fuzz targets are
# defined, linking the instrumented libraries they exercise. In the normal build, the sanitizer suite
# is a sub-build of this same tree with clang, -fsanitize=address,undefined and GRASPD_FUZZ, in
# build/sanitize, built after everything else; ctest then runs each fuzzer for a bounded time on
# its seed corpus and regressions, and proto_tests as built there.
if(GRASPD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRASPD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  find_package(assimp REQUIRED)
  find_package(tinyxml2 REQUIRED)
  set(objects ${PROJECT_SOURCE_DIR}/physics/objects)
  set(experiment ${PROJECT_SOURCE_DIR}/server/experiment)
  # The whole sub-build is instrumented (-fsanitize=fuzzer-no-link, top-level CMakeLists.txt), so
  # each fuzzer links the libraries under test; the few physics and experiment files it needs
  # (their libraries pull in Bullet and PCL) are compiled once, here.
  add_library(fuzz_model_readers OBJECT ${objects}/mesh_io.cpp ${objects}/mesh_cleaning.cpp
    ${objects}/triangle_mesh.cpp ${objects}/gazebo_model.cpp ${objects}/urdf_model.cpp
    ${objects}/obj_parts.cpp ${objects}/primitives.cpp)
  target_include_directories(fuzz_model_readers PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_model_readers PUBLIC graspd_core assimp::assimp tinyxml2::tinyxml2)
  add_executable(fuzz_request_line fuzz_request_line.cpp)
  target_link_libraries(fuzz_request_line PRIVATE graspd_proto)
  add_executable(fuzz_cloud_readers fuzz_cloud_readers.cpp)
  target_link_libraries(fuzz_cloud_readers PRIVATE graspd_core)
  add_executable(fuzz_mesh_reader fuzz_mesh_reader.cpp)
  target_link_libraries(fuzz_mesh_reader PRIVATE fuzz_model_readers)
  add_executable(fuzz_model_files fuzz_model_files.cpp)
  target_link_libraries(fuzz_model_files PRIVATE fuzz_model_readers)
  add_executable(fuzz_shard_manifest fuzz_shard_manifest.cpp ${experiment}/shard_manifest.cpp
    ${experiment}/shard_files.cpp)
  target_link_libraries(fuzz_shard_manifest PRIVATE graspd_core nlohmann_json::nlohmann_json)
  foreach(target fuzz_request_line fuzz_cloud_readers fuzz_mesh_reader fuzz_model_files
      fuzz_shard_manifest)
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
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
# core_tests under ASan (about 2.5 minutes of CI's build and test time) is left to
# sanitize_all.sh, which runs every suite: CI keeps to well under 40 minutes on 2 cores.
set(sanitized_targets fuzz_request_line fuzz_cloud_readers fuzz_mesh_reader fuzz_model_files
  fuzz_shard_manifest proto_tests)
set(build_targets)
foreach(target ${sanitized_targets})
  list(APPEND build_targets --target ${target})
endforeach()
ExternalProject_Add(sanitizer_suite
  SOURCE_DIR ${PROJECT_SOURCE_DIR}
  BINARY_DIR ${sanitize_dir}
  CMAKE_GENERATOR ${CMAKE_GENERATOR}
  CMAKE_ARGS -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=${GRASPD_CLANG}
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -DNDEBUG" -DGRASPD_SANITIZE_DEBUG_INFO=-gline-tables-only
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
set(sanitized_filter_proto_tests "*")
foreach(suite proto_tests)
  add_test(NAME sanitized.${suite} COMMAND ${sanitize_dir}/tests/${suite} --gtest_brief=1
    --gtest_filter=${sanitized_filter_${suite}})
  set_tests_properties(sanitized.${suite} PROPERTIES TIMEOUT 900 ENVIRONMENT "${sanitizer_env}")
endforeach()
