// fuzz_request_line.cpp — libFuzzer target: one line as the server's network thread receives
// it. The line is parsed as a JSON-RPC request (depth and duplicate-key limits included), checked
// against the method table, its base64 members decoded, and an answer built and serialised. The
// only exception allowed out of the protocol layer is RpcError, which the server turns into an
// error answer; anything else (a JSON type error in a validator, say) would be an internal error,
// so it aborts here and libFuzzer keeps the input.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "proto/base64.h"
#include "proto/jsonrpc.h"
#include "proto/methods.h"
#include "proto/schema.h"

using graspd::proto::RpcError;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string line(reinterpret_cast<const char*>(data), size);
  nlohmann::json id;
  try {
    const graspd::proto::Request request = graspd::proto::parse_request(line, id);
    const graspd::proto::MethodSpec* spec = graspd::proto::find_method(request.method);
    if (spec == nullptr) return 0;
    graspd::proto::validate_params(*spec, request.params);
    for (const auto& [key, value] : request.params.items())
      if (value.is_string() && key.ends_with("_base64")) try {
          (void)graspd::proto::decode_float32(value.get_ref<const std::string&>());
        } catch (const std::invalid_argument&) {  // documented: a length that is not 4·n
        }
    (void)graspd::proto::to_line(graspd::proto::make_result(id, request.params));
  } catch (const RpcError& e) {
    (void)graspd::proto::to_line(graspd::proto::make_error(id, e.code(), e.what(), e.data()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not an RpcError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
