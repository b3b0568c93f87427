// jsonrpc.cpp — JSON-RPC 2.0 request parsing and message construction.
#include "proto/jsonrpc.h"

#include <algorithm>
#include <atomic>
#include <set>
#include <vector>

namespace graspd::proto {
namespace {

// Thrown from inside the parser to stop at once: a line nested past the limit or with a
// repeated key is refused without building the rest of it.
struct Refused {
  std::string why;
};

nlohmann::json parse_checked(const std::string& line) {
  std::vector<std::set<std::string>> keys;  // one set per open object
  const nlohmann::json::parser_callback_t check =
      [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
        using Event = nlohmann::json::parse_event_t;
        if (depth > kMaxJsonDepth)
          throw Refused{"nesting deeper than " + std::to_string(kMaxJsonDepth) + " levels"};
        if (event == Event::object_start) keys.emplace_back();
        if (event == Event::object_end && !keys.empty()) keys.pop_back();
        if (event == Event::key && !keys.empty() &&
            !keys.back().insert(parsed.get<std::string>()).second)
          throw Refused{"the key '" + parsed.get<std::string>() + "' appears twice in one object"};
        return true;
      };
  try {
    return nlohmann::json::parse(line, check, /*allow_exceptions=*/false);
  } catch (const Refused& refused) {
    throw RpcError(ErrorCode::invalid_request, "refused: " + refused.why);
  }
}

}  // namespace

Request parse_request(const std::string& line, nlohmann::json& id_out) {
  id_out = nullptr;
  nlohmann::json message = parse_checked(line);
  if (message.is_discarded()) throw RpcError(ErrorCode::parse_error, "the line is not valid JSON");
  if (message.is_array())
    throw RpcError(ErrorCode::invalid_request,
                   "batch requests are not supported: send one request per line");
  if (!message.is_object())
    throw RpcError(ErrorCode::invalid_request, "a request must be a JSON object");
  Request request;
  const auto id = message.find("id");
  if (id != message.end()) {
    if (!id->is_string() && !id->is_number_integer() && !id->is_null())
      throw RpcError(ErrorCode::invalid_request, "'id' must be a string, an integer or null");
    id_out = *id;
    request.id = *id;
  } else {
    request.is_notification = true;
  }
  const auto version = message.find("jsonrpc");
  if (version == message.end() || *version != "2.0")
    throw RpcError(ErrorCode::invalid_request, "'jsonrpc' must be \"2.0\"");
  const auto method = message.find("method");
  if (method == message.end() || !method->is_string() ||
      method->get_ref<const std::string&>().empty())
    throw RpcError(ErrorCode::invalid_request, "'method' must be a non-empty string");
  request.method = method->get<std::string>();
  const auto params = message.find("params");
  if (params == message.end() || params->is_null()) {
    request.params = nlohmann::json::object();
  } else if (params->is_object()) {
    request.params = std::move(*params);
  } else {
    throw RpcError(ErrorCode::invalid_request,
                   "'params' must be an object (graspd takes named parameters only)");
  }
  for (const auto& [key, value] : message.items())
    if (key != "jsonrpc" && key != "id" && key != "method" && key != "params")
      throw RpcError(ErrorCode::invalid_request, "unknown request member '" + key + "'");
  return request;
}

nlohmann::json make_request(const nlohmann::json& id, const std::string& method,
                            const nlohmann::json& params) {
  nlohmann::json message = {{"jsonrpc", "2.0"}, {"method", method}};
  if (!params.is_null()) message["params"] = params;
  if (!id.is_null()) message["id"] = id;
  return message;
}

nlohmann::json make_result(const nlohmann::json& id, nlohmann::json result) {
  return {{"jsonrpc", "2.0"}, {"id", id}, {"result", std::move(result)}};
}

nlohmann::json make_error(const nlohmann::json& id, ErrorCode code, const std::string& message,
                          const nlohmann::json& data) {
  nlohmann::json error = {{"code", static_cast<int>(code)}, {"message", message}};
  if (!data.is_null()) error["data"] = data;
  return {{"jsonrpc", "2.0"}, {"id", id}, {"error", std::move(error)}};
}

nlohmann::json make_notification(const std::string& method, nlohmann::json params) {
  return {{"jsonrpc", "2.0"}, {"method", method}, {"params", std::move(params)}};
}

std::string to_line(const nlohmann::json& message) {
  // Large base64 members of a result (descriptor matrices, clouds) are spliced in after
  // dumping the rest: nlohmann's escaping runs byte by byte and would cost more than computing
  // the descriptors, and base64 needs no escaping.
  constexpr std::size_t kSpliceBytes = 1 << 16;
  const auto result = message.find("result");
  std::vector<std::pair<std::string, const std::string*>> spliced;
  if (result != message.end() && result->is_object())
    for (const auto& [key, value] : result->items())
      if (value.is_string() && key.size() > 7 && key.compare(key.size() - 7, 7, "_base64") == 0 &&
          value.get_ref<const std::string&>().size() >= kSpliceBytes)
        spliced.emplace_back(key, &value.get_ref<const std::string&>());
  if (spliced.empty()) {
    std::string line = message.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    line.push_back('\n');
    return line;
  }
  // The message without the spliced strings (a plain copy would copy them too: megabytes of
  // fresh memory), each replaced by its placeholder.
  static std::atomic<std::uint64_t> counter{0};
  const std::string tag = "splice" + std::to_string(++counter) + "-";  // unique per call
  nlohmann::json copy = nlohmann::json::object();
  for (const auto& [key, value] : message.items())
    if (key != "result") copy[key] = value;
  nlohmann::json& copied_result = copy["result"] = nlohmann::json::object();
  for (const auto& item : result->items()) {
    const std::string& key = item.key();
    const auto is_spliced =
        std::find_if(spliced.begin(), spliced.end(), [&](const auto& s) { return s.first == key; });
    copied_result[key] =
        is_spliced == spliced.end()
            ? item.value()
            : nlohmann::json("\x01" + tag + std::to_string(is_spliced - spliced.begin()));
  }
  std::string text = copy.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string line;
  std::size_t total = text.size() + 1;
  for (const auto& [key, value] : spliced) total += value->size();
  line.reserve(total);
  std::size_t from = 0;
  for (std::size_t i = 0; i < spliced.size(); ++i) {
    // The placeholder's control character was escaped by dump().
    const std::string marker = "\\u0001" + tag + std::to_string(i);
    const std::size_t at = text.find(marker, from);
    line.append(text, from, at - from);
    line += *spliced[i].second;
    from = at + marker.size();
  }
  line.append(text, from, std::string::npos);
  line.push_back('\n');
  return line;
}

}  // namespace graspd::proto
