# clients — speak only proto (never core or physics): the blocking C++ RPC client library,
# graspctl (command line), graspd-load (load generator). The Python client is in python/;
# slurm/ runs graspd's sharded commands on a Slurm cluster (graspd-slurm and its job scripts).
add_library(graspd_client rpc/rpc_client.cpp)
graspd_layer_includes(graspd_client clients)
target_link_libraries(graspd_client PUBLIC graspd_proto)
target_compile_options(graspd_client PRIVATE ${GRASPD_WARNINGS})

add_executable(graspctl graspctl/main.cpp graspctl/client_session.cpp
  graspctl/server_commands.cpp graspctl/object_commands.cpp graspctl/job_commands.cpp
  graspctl/experiment_command.cpp graspctl/benchmark_command.cpp)
target_link_libraries(graspctl PRIVATE graspd_client graspd_proto_flags CLI11::CLI11)
target_compile_options(graspctl PRIVATE ${GRASPD_WARNINGS})
graspd_precompile_headers(graspctl <CLI/CLI.hpp> <nlohmann/json.hpp>)
target_compile_definitions(graspctl PRIVATE GRASPD_VERSION="${PROJECT_VERSION}")

add_executable(graspd-load load/graspd_load.cpp)
target_link_libraries(graspd-load PRIVATE graspd_client CLI11::CLI11 Threads::Threads)
target_compile_options(graspd-load PRIVATE ${GRASPD_WARNINGS})
target_compile_definitions(graspd-load PRIVATE GRASPD_VERSION="${PROJECT_VERSION}")

install(TARGETS graspctl graspd-load RUNTIME DESTINATION bin)
install(PROGRAMS slurm/graspd-slurm DESTINATION bin)
install(PROGRAMS slurm/graspd_shard.sbatch slurm/graspd_merge.sbatch slurm/graspd_grid.sbatch
  slurm/graspd_learn.sbatch DESTINATION share/graspd/slurm)
