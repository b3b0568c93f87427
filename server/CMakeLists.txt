# server — the graspd binary: the offline subcommands (commands/), the experiment server
# (daemon/: sockets, sessions, dispatch, jobs, stores) and the experiment layer both build on
# (experiment/). Asio appears only in daemon/network.cpp.
find_package(spdlog REQUIRED)
find_package(SQLite3 REQUIRED)

# three.js for report.html's 3D view, vendored from npm at configure time (setup.sh installs
# npm); without it the report has its tables and plots and says why the 3D view is missing.
set(GRASPD_THREE_VERSION 0.170.0)
set(GRASPD_THREE_DIR ${CMAKE_BINARY_DIR}/vendor/three-${GRASPD_THREE_VERSION} CACHE PATH
  "where three.js is vendored (a sub-build shares the main build's)")
set(GRASPD_THREE_JS ${GRASPD_THREE_DIR}/package/build/three.module.min.js)
if(NOT EXISTS ${GRASPD_THREE_JS})
  find_program(GRASPD_NPM npm)
  if(GRASPD_NPM)
    file(MAKE_DIRECTORY ${GRASPD_THREE_DIR})
    execute_process(COMMAND ${GRASPD_NPM} pack three@${GRASPD_THREE_VERSION} --silent
      WORKING_DIRECTORY ${GRASPD_THREE_DIR} RESULT_VARIABLE npm_result OUTPUT_QUIET ERROR_QUIET)
    if(npm_result EQUAL 0)
      execute_process(COMMAND ${CMAKE_COMMAND} -E tar xzf three-${GRASPD_THREE_VERSION}.tgz
        package/build/three.module.min.js package/LICENSE package/package.json
        WORKING_DIRECTORY ${GRASPD_THREE_DIR})
    endif()
  endif()
  if(NOT EXISTS ${GRASPD_THREE_JS})
    message(WARNING "three.js ${GRASPD_THREE_VERSION} could not be fetched with npm: "
      "report.html will have no 3D view")
  endif()
endif()

# server/experiment — the experiment layer: the learning experiment on the simulated grasps
# (features per attempt, the SVM searches, the experiments), its report, the grasp records and
# the files of sharded runs. Below the daemon and the commands, above physics and core: its own
# include root shows it core, physics and itself only (graspd_layer_includes).
add_library(graspd_experiment
  experiment/attempt_features.cpp
  experiment/grasp_experiment.cpp
  experiment/grasp_dataset.cpp
  experiment/search_shard.cpp
  experiment/experiment_setup.cpp
  experiment/grasp_record_json.cpp
  experiment/param_json.cpp
  experiment/descriptor_parameters.cpp
  experiment/experiment_json.cpp
  experiment/experiment_report.cpp
  experiment/experiment_html.cpp
  experiment/report_html.cpp
  experiment/roc_svg.cpp
  experiment/headless_browser.cpp
  experiment/shard_records.cpp
  experiment/shard_manifest.cpp
  experiment/records_file.cpp
  experiment/shard_files.cpp
  experiment/grid_shards.cpp
  experiment/grasp_planners.cpp
  experiment/benchmark.cpp
  experiment/benchmark_report.cpp
  experiment/given_grasps.cpp
  experiment/frame_planning.cpp
  experiment/leave_one_out.cpp)
graspd_layer_includes(graspd_experiment server/experiment)
target_link_libraries(graspd_experiment PUBLIC graspd_physics graspd_learning graspd_proto
  nlohmann_json::nlohmann_json)
target_compile_definitions(graspd_experiment PRIVATE GRASPD_VERSION="${PROJECT_VERSION}"
  GRASPD_THREE_JS="${GRASPD_THREE_JS}")
target_compile_options(graspd_experiment PRIVATE ${GRASPD_WARNINGS})
graspd_precompile_headers(graspd_experiment <nlohmann/json.hpp> <Eigen/Core>)

add_library(graspd_daemon
  daemon/cloud_points.cpp
  daemon/config.cpp
  daemon/data_paths.cpp
  daemon/database.cpp
  daemon/dispatcher.cpp
  daemon/handlers_descriptors.cpp
  daemon/handlers_jobs.cpp
  daemon/handlers_models.cpp
  daemon/handlers_objects.cpp
  daemon/handlers_server.cpp
  daemon/job_manager.cpp
  daemon/job_storage_pause.cpp
  daemon/network.cpp
  daemon/object_registry.cpp
  daemon/output_file.cpp
  daemon/report_folders.cpp
  daemon/auth_throttle.cpp
  daemon/served_methods.cpp
  daemon/server.cpp
  daemon/stored_object.cpp
  daemon/sweep_job.cpp
  daemon/experiment_job.cpp
  daemon/benchmark_job.cpp
  daemon/task_pool.cpp
)
graspd_layer_includes(graspd_daemon server)
target_link_libraries(graspd_daemon PUBLIC graspd_core graspd_physics graspd_proto graspd_experiment
  spdlog::spdlog SQLite::SQLite3 Threads::Threads)
target_compile_definitions(graspd_daemon PRIVATE GRASPD_VERSION="${PROJECT_VERSION}"
  ASIO_STANDALONE ASIO_NO_DEPRECATED)
target_compile_options(graspd_daemon PRIVATE ${GRASPD_WARNINGS})
graspd_precompile_headers(graspd_daemon <nlohmann/json.hpp> <spdlog/spdlog.h> <Eigen/Core>)

add_library(graspd_commands
  commands/capture.cpp
  commands/cloud_preparation.cpp
  commands/describe.cpp
  commands/normals.cpp
  commands/number_validators.cpp
  commands/param_flags.cpp
  commands/progress_bar.cpp
  commands/run_guarded.cpp
  commands/serve.cpp
  commands/malloc_huge_pages.cpp
  commands/stock_objects.cpp
  commands/sweep.cpp
  commands/merge.cpp
  commands/experiment.cpp
  commands/benchmark.cpp
  commands/execute.cpp
  commands/graspd_cli.cpp
)
graspd_layer_includes(graspd_commands server)
target_link_libraries(graspd_commands PUBLIC graspd_core graspd_physics CLI11::CLI11
  PRIVATE graspd_daemon graspd_experiment graspd_proto_flags nlohmann_json::nlohmann_json)
# Stock models when --objects-dir is not given: the installed copy, else this source tree's
# (stock_objects.h).
target_compile_definitions(graspd_commands PRIVATE GRASPD_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  GRASPD_VERSION="${PROJECT_VERSION}")
target_compile_options(graspd_commands PRIVATE ${GRASPD_WARNINGS})
graspd_precompile_headers(graspd_commands <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Core>)

add_executable(graspd main.cpp)
add_dependencies(graspd graspd_pcl)  # loaded at run time for the baselines
target_link_libraries(graspd PRIVATE graspd_commands)
target_compile_options(graspd PRIVATE ${GRASPD_WARNINGS})

# `cmake --install build --prefix PREFIX`: the binaries in PREFIX/bin, the PCL baselines module
# in PREFIX/lib/graspd (core/features/baselines.cpp looks there), the stock models and their
# licences in PREFIX/share/graspd/data (stock_objects.h). The container image is this layout.
install(TARGETS graspd RUNTIME DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/objects DESTINATION share/graspd/data)
