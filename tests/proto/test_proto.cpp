// test_proto.cpp — the wire protocol on its own: base64 float32, request parsing, parameter
// validation against the method table, the OpenRPC document generated from it, and the
// benchmark's answer read from its results.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "proto/base64.h"
#include "proto/benchmark_table.h"
#include "proto/jsonrpc.h"
#include "proto/methods.h"

namespace graspd::proto {
namespace {

using nlohmann::json;

TEST(Base64, KnownVectorsAndRoundTrip) {
  auto bytes = [](const std::string& s) { return std::vector<std::uint8_t>(s.begin(), s.end()); };
  EXPECT_EQ(base64_encode(bytes("")), "");
  EXPECT_EQ(base64_encode(bytes("f")), "Zg==");
  EXPECT_EQ(base64_encode(bytes("fo")), "Zm8=");
  EXPECT_EQ(base64_encode(bytes("foo")), "Zm9v");
  EXPECT_EQ(base64_encode(bytes("foobar")), "Zm9vYmFy");
  EXPECT_EQ(base64_decode("Zm9vYg=="), bytes("foob"));
  // 1.0f is 0x3F800000, little-endian 00 00 80 3F.
  EXPECT_EQ(encode_float32(std::vector<float>{1.0f}), "AACAPw==");
  const std::vector<float> values = {0.0f, -1.5f, 3.25e-7f, 1e30f, std::nanf("")};
  const std::vector<float> back = decode_float32(encode_float32(values));
  ASSERT_EQ(back.size(), values.size());
  for (std::size_t i = 0; i + 1 < values.size(); ++i) EXPECT_EQ(back[i], values[i]);
  EXPECT_TRUE(std::isnan(back.back()));
}

TEST(Base64, RejectsMalformedText) {
  EXPECT_THROW(base64_decode("abc"), std::invalid_argument);    // length
  EXPECT_THROW(base64_decode("ab!d"), std::invalid_argument);   // alphabet
  EXPECT_THROW(base64_decode("a=bc"), std::invalid_argument);   // padding inside
  EXPECT_THROW(decode_float32("Zm8="), std::invalid_argument);  // 2 bytes: not a float
}

int parse_error_code(const std::string& line) {
  json id;
  try {
    parse_request(line, id);
  } catch (const RpcError& e) {
    return static_cast<int>(e.code());
  }
  return 0;
}

TEST(JsonRpc, ParsesRequestsAndNotifications) {
  json id;
  const Request r = parse_request(
      R"({"jsonrpc":"2.0","id":"a","method":"job.status","params":{"job":"job-1"}})", id);
  EXPECT_EQ(r.method, "job.status");
  EXPECT_EQ(r.id, "a");
  EXPECT_FALSE(r.is_notification);
  EXPECT_EQ(r.params["job"], "job-1");
  const Request n = parse_request(R"({"jsonrpc":"2.0","method":"server.health"})", id);
  EXPECT_TRUE(n.is_notification);
  EXPECT_TRUE(n.params.is_object());
  EXPECT_EQ(parse_error_code("{"), -32700);
  EXPECT_EQ(parse_error_code("[]"), -32600);
  EXPECT_EQ(parse_error_code(R"({"jsonrpc":"2.0","id":true,"method":"x"})"), -32600);
  EXPECT_EQ(parse_error_code(R"({"jsonrpc":"2.0","id":1,"method":"x","params":[]})"), -32600);
  // The id is recovered for the error response whenever it could be read.
  EXPECT_EQ(parse_error_code(R"({"jsonrpc":"2.0","id":9,"method":3})"), -32600);
  try {
    parse_request(R"({"jsonrpc":"2.0","id":9,"method":3})", id);
  } catch (const RpcError&) {
  }
  EXPECT_EQ(id, 9);
}

TEST(JsonRpc, LinesAreCompactAndTerminated) {
  const std::string line = to_line(make_error(3, ErrorCode::not_found, "no job 'x'"));
  EXPECT_EQ(line, R"({"error":{"code":-32002,"message":"no job 'x'"},"id":3,"jsonrpc":"2.0"})"
                  "\n");
  // Invalid UTF-8 from a client is replaced, never thrown.
  EXPECT_NO_THROW(to_line(make_result(1, std::string("\xff\xfe"))));
}

int validation_error(const std::string& method, const json& params) {
  try {
    validate_params(*find_method(method), params);
  } catch (const RpcError& e) {
    EXPECT_EQ(e.code(), ErrorCode::invalid_params);
    return 1;
  }
  return 0;
}

TEST(Schema, ValidatesTypesRangesChoicesAndNames) {
  EXPECT_EQ(validation_error("job.results", {{"job", "job-1"}, {"limit", 10}}), 0);
  EXPECT_EQ(validation_error("job.results", {{"limit", 10}}), 1);                 // required
  EXPECT_EQ(validation_error("job.results", {{"job", "j"}, {"limit", 0}}), 1);    // minimum
  EXPECT_EQ(validation_error("job.results", {{"job", "j"}, {"limit", 1.5}}), 1);  // integer
  EXPECT_EQ(validation_error("job.results", {{"job", "j"}, {"limti", 5}}), 1);    // unknown name
  EXPECT_EQ(validation_error("descriptor.compute", {{"object", "o"}, {"method", "sift"}}),
            1);  // choice
  EXPECT_EQ(validation_error("descriptor.compute", {{"object", "o"}, {"points", {1, "2"}}}),
            1);  // items
  EXPECT_EQ(validation_error("object.submit",
                             {{"type", "primitive"}, {"shape", "box"}, {"size_m", {0.1, 0.1}}}),
            1);  // length
  EXPECT_EQ(
      validation_error("object.submit",
                       {{"type", "primitive"}, {"shape", "box"}, {"size_m", {0.1, 0.1, 0.1}}}),
      0);
  // Element ranges: every roll within one turn either way.
  EXPECT_EQ(validation_error("sweep.start", {{"angles_deg", {0, -360, 360}}}), 0);
  EXPECT_EQ(validation_error("sweep.start", {{"angles_deg", {0, 360.5}}}), 1);
  try {
    validate_params(*find_method("grasp.plan"), {{"angles_deg", {0, 400}}});
    ADD_FAILURE() << "a roll of 400° was accepted";
  } catch (const RpcError& e) {
    EXPECT_NE(std::string(e.what()).find("element 1 must be in -360…360 (got 400)"),
              std::string::npos)
        << e.what();
  }
}

TEST(Schema, OpenRpcDocumentDescribesEveryMethod) {
  const json doc = openrpc_document(method_specs(), "0.1.0");
  EXPECT_EQ(doc["openrpc"], "1.2.6");
  ASSERT_EQ(doc["methods"].size(), method_specs().size());
  json results;
  for (const json& m : doc["methods"])
    if (m["name"] == "job.results") results = m;
  ASSERT_TRUE(results.is_object());
  EXPECT_EQ(results["params"][2]["name"], "limit");
  EXPECT_EQ(results["params"][2]["schema"]["maximum"], 1000);
  EXPECT_EQ(results["params"][2]["schema"]["default"], 100);
  for (const json& m : doc["methods"]) {
    if (m["name"] != "sweep.start") continue;
    for (const json& p : m["params"])
      if (p["name"] == "angles_deg") {
        EXPECT_EQ(p["schema"]["items"]["maximum"], 360);
      }
  }
  for (const json& m : doc["methods"])
    for (const json& e : m["errors"]) {
      const std::string ref = e["$ref"];
      const std::string code = ref.substr(ref.rfind('/') + 1);
      EXPECT_TRUE(doc["components"]["errors"].contains(code)) << ref;
    }
  // Names are unique.
  std::set<std::string> names;
  for (const MethodSpec& m : method_specs()) EXPECT_TRUE(names.insert(m.name).second) << m.name;
}

}  // namespace
}  // namespace graspd::proto

namespace graspd::proto {
namespace {

TEST(JsonRpc, LargeBase64MembersAreSplicedVerbatim) {
  std::vector<float> values(40000);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(i) * 0.5f;
  const json result = {{"a_base64", encode_float32(values)},
                       {"b_base64", encode_float32({values.data(), 20000})},
                       {"name", "\x01splice1-0"},
                       {"small_base64", "AACAPw=="}};
  const std::string line = to_line(make_result(5, result));
  ASSERT_EQ(line.back(), '\n');
  const json back = json::parse(line);
  EXPECT_EQ(back, make_result(5, result));  // the same message as a plain dump would give
  EXPECT_EQ(line, make_result(5, result).dump() + "\n");
}

// The answer names what the intervals separate, not a ranking they do not support.
TEST(BenchmarkAnswer, NamesTheModelsWhoseIntervalsLieAboveTheBaselines) {
  const auto tally = [](int successes, int poses, double low, double high) {
    return json{
        {"top_successes", successes},  {"n_poses", poses}, {"success_at_1_ci", {low, high}},
        {"pick_successes", successes}, {"n_picks", poses}, {"success_at_k_ci", {low, high}}};
  };
  json results = {{"test_objects", {"hammer", "ycb/YcbPear"}},
                  {"poses", json::array()},
                  {"k", 1},
                  {"planners",
                   {{"random", tally(2, 10, 0.05, 0.50)},
                    {"antipodal", tally(5, 10, 0.24, 0.76)},
                    {"model:dch", tally(9, 10, 0.60, 0.98)},
                    {"model:roll", tally(4, 10, 0.17, 0.69)}}},
                  {"upper_bound", tally(10, 10, 0.72, 1.0)}};
  for (int i = 0; i < 10; ++i)
    results["poses"].push_back({{"candidates", 4}, {"candidate_successes", 1}});
  const BenchmarkAnswer a = benchmark_answer(results);
  EXPECT_NE(a.question.find("on 10 resting poses of hammer, ycb/YcbPear"), std::string::npos)
      << a.question;
  EXPECT_EQ(a.answer,
            "model:dch's top pick succeeds most often (9/10, 0.60-0.98); model:dch's interval "
            "lies above random's (2/10, 0.05-0.50); no model's interval lies above antipodal's "
            "(5/10, 0.24-0.76). Best candidate (the bound): 10/10, 0.72-1.00.");
  EXPECT_EQ(benchmark_answer_text(results).rfind("Question: on 10", 0), 0u);
  // Nothing to compare with: no answer.
  results["planners"].erase("random");
  results["planners"].erase("antipodal");
  EXPECT_TRUE(benchmark_answer(results).answer.empty());
  EXPECT_EQ(benchmark_answer_text(results), "");
}

}  // namespace
}  // namespace graspd::proto
