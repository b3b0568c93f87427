# graspd — top-level build. One library target per layer folder:
#   core (geometry, descriptors; PCL only inside a few .cpp files) ← physics ← server;
#   proto is shared by server and clients. tests/ holds the GoogleTest suites and benchmarks.
cmake_minimum_required(VERSION 3.22)
# C is enabled as well as CXX because Debian's PCL pulls in VTK, whose targets need MPI's C target.
project(graspd VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRASPD_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GRASPD_BUILD_BENCHMARKS "Build the benchmark programs" ON)

# Sanitizer builds (tests/fuzz/README.md): every target of this build gets -fsanitize=<list>.
# The normal build leaves it empty and builds the ASan+UBSan suite as a clang sub-build.
set(GRASPD_SANITIZE "" CACHE STRING "-fsanitize list for the whole build: address,undefined or thread")
option(GRASPD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
# With the fuzz targets, everything carries libFuzzer's coverage instrumentation, so that the
# fuzzers link the same libraries the sanitized tests do instead of compiling their sources again.
if(GRASPD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
# CI's sub-build asks for line tables only: enough for the sanitizers' stack traces, and much
# quicker to compile than full debug information.
set(GRASPD_SANITIZE_DEBUG_INFO "-g" CACHE STRING "debug-information flag of a sanitizer build")
if(GRASPD_SANITIZE)
  add_compile_options(-fsanitize=${GRASPD_SANITIZE} -fno-omit-frame-pointer
    ${GRASPD_SANITIZE_DEBUG_INFO})
  add_link_options(-fsanitize=${GRASPD_SANITIZE})
  if(GRASPD_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()

# Warnings for our own code only (third-party headers are included as SYSTEM). setup.sh makes
# them errors (GRASPD_WERROR) on the toolchain it installs, so CI keeps our code warning-free.
set(GRASPD_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
option(GRASPD_WERROR "Treat warnings in graspd's own code as errors" OFF)
if(GRASPD_WERROR)
  list(APPEND GRASPD_WARNINGS -Werror)
endif()

# The DCH loops' compile options (core/CMakeLists.txt, and the digest builds of
# tests/CMakeLists.txt). They are written for auto-vectorisation: -fno-math-errno and
# -fno-trapping-math let sqrt and guarded divisions vectorise (no -ffast-math: NaN handling and
# operation order must stay exact and reproducible); -ffp-contract=off because GCC's AVX-512
# clones may use FMA, which rounds differently from the AVX2 and baseline versions.
set(GRASPD_KERNEL_OPTIONS -O3 -fno-math-errno -fno-trapping-math -ffp-contract=off)

# Precompiled headers: the large header-only libraries most of a target's files include
# (nlohmann/json, CLI11, spdlog, GoogleTest, Eigen) are parsed once per target instead of once
# per file. They are included into every file of the target, so a file that forgets its own
# #include still compiles here: -DGRASPD_PRECOMPILE_HEADERS=OFF checks that each file stands
# alone.
option(GRASPD_PRECOMPILE_HEADERS "Precompile the heavy third-party headers per target" ON)
function(graspd_precompile_headers target)
  if(GRASPD_PRECOMPILE_HEADERS)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

# Include roots that show the layer. Every include of graspd's own code is project-rooted
# ("physics/objects/mesh_io.h"). A layer's targets do not get the source tree as their include
# directory but a folder of the build tree that holds one link, <layer> -> the layer's source
# folder (Bazel's include_prefix works the same way). A target thus sees its own layer and the
# layers it links, and nothing else: an include that runs back up a layer does not compile.
# A layer inside another one's folder ("server/experiment", below the daemon and the commands)
# gets a root of its own that holds only that folder. (The ctest `layering` checks the same on
# the sources, with the rules spelled out.)
function(graspd_layer_includes target layer)
  string(REPLACE "/" "_" root_name ${layer})
  set(root ${PROJECT_BINARY_DIR}/include_roots/${root_name})
  get_filename_component(parent ${root}/${layer} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${layer} ${root}/${layer} SYMBOLIC)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${root}>)
endfunction()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# Only the PCL modules we use; their include dirs are attached to the few PCL translation units.
find_package(PCL 1.12 REQUIRED COMPONENTS common features search kdtree)

add_subdirectory(core)
add_subdirectory(physics)
add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(clients)

if(GRASPD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
