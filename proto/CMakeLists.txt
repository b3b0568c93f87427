# proto — the wire protocol shared by the server and the clients: JSON-RPC framing, error codes,
# the method table (validation and OpenRPC), base64 float32. Depends on nlohmann::json only.
add_library(graspd_proto jsonrpc.cpp schema.cpp methods.cpp methods_server.cpp methods_objects.cpp
  methods_descriptors.cpp methods_jobs.cpp methods_models.cpp requests.cpp base64.cpp
  benchmark_table.cpp experiment_answer.cpp)
graspd_layer_includes(graspd_proto proto)
target_link_libraries(graspd_proto PUBLIC nlohmann_json::nlohmann_json)
target_compile_options(graspd_proto PRIVATE ${GRASPD_WARNINGS})
graspd_precompile_headers(graspd_proto <nlohmann/json.hpp>)

# The request tables as command-line flags (request_flags.h), for graspd's and graspctl's
# commands: a library of its own, so that proto itself needs no CLI11.
add_library(graspd_proto_flags request_flags.cpp cli_hints.cpp)
target_link_libraries(graspd_proto_flags PUBLIC graspd_proto PRIVATE CLI11::CLI11)
target_compile_options(graspd_proto_flags PRIVATE ${GRASPD_WARNINGS})
