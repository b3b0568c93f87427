# server — the graspd binary. For now its offline subcommands (describe, normals, capture, sweep); the daemon
# (sockets, sessions, jobs, stores) will live beside them in this folder.
add_library(graspd_commands
  commands/capture.cpp
  commands/cloud_preparation.cpp
  commands/describe.cpp
  commands/normals.cpp
  commands/progress_bar.cpp
  commands/run_guarded.cpp
  commands/sweep.cpp
)
target_include_directories(graspd_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graspd_commands PUBLIC graspd_core graspd_physics CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json)
# Stock models for `graspd capture`; --objects-dir overrides it for an installed binary.
target_compile_definitions(graspd_commands PRIVATE GRASPD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(graspd_commands PRIVATE ${GRASPD_WARNINGS})

add_executable(graspd main.cpp)
add_dependencies(graspd graspd_pcl)  # loaded at run time for the baselines
target_link_libraries(graspd PRIVATE graspd_commands)
target_compile_definitions(graspd PRIVATE GRASPD_VERSION="${PROJECT_VERSION}")
target_compile_options(graspd PRIVATE ${GRASPD_WARNINGS})
