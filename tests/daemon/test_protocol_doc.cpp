// test_protocol_doc.cpp — proto/README.md cannot drift: every documented method and parameter
// is in the method table and vice versa, and every example request, sent in order to a live
// server, gets the documented answer (every member shown, with that value) and a result of the
// shape its OpenRPC result schema gives.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "proto/methods.h"
#include "result_schema.h"
#include "server/daemon/served_methods.h"
#include "server_process.h"

namespace graspd::testing {
namespace {

using nlohmann::json;

const std::set<std::string> kVolatile = {"created_at", "started_at", "finished_at",
                                         "uptime_s",   "pid",        "endpoints"};
const char* const kToken = "correct-horse-battery-staple";

std::string read_doc() {
  std::ifstream in(std::string(GRASPD_SOURCE_DIR) + "/proto/README.md");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Every member of `expected` is in `actual` with the same value (arrays: same length, element by
// element). Returns "" or where they differ.
std::string difference(const json& expected, const json& actual, const std::string& path) {
  if (expected.is_object()) {
    if (!actual.is_object()) return path + ": expected an object, got " + actual.dump();
    for (const auto& [key, value] : expected.items()) {
      if (!actual.contains(key)) return path + "." + key + ": missing";
      if (kVolatile.count(key)) continue;
      if (auto m = difference(value, actual[key], path + "." + key); !m.empty()) return m;
    }
    return "";
  }
  if (expected.is_array()) {
    if (!actual.is_array() || actual.size() != expected.size())
      return path + ": expected " + std::to_string(expected.size()) + " elements, got " +
             actual.dump().substr(0, 200);
    for (std::size_t i = 0; i < expected.size(); ++i)
      if (auto m = difference(expected[i], actual[i], path + "[" + std::to_string(i) + "]");
          !m.empty())
        return m;
    return "";
  }
  if (expected.is_number() && actual.is_number())
    return expected.get<double>() == actual.get<double>()
               ? ""
               : path + ": " + expected.dump() + " ≠ " + actual.dump();
  return expected == actual ? "" : path + ": " + expected.dump() + " ≠ " + actual.dump();
}

std::string section_of(const std::string& doc, const std::string& method) {
  const auto start = doc.find("### " + method + "\n");
  if (start == std::string::npos) return "";
  const auto end = doc.find("\n#", start + 4);
  return doc.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

TEST(ProtocolDoc, EveryMethodAndParameterIsDocumented) {
  const std::string doc = read_doc();
  ASSERT_FALSE(doc.empty());
  for (const proto::MethodSpec& m : server::served_methods()) {
    const std::string section = section_of(doc, m.name);
    ASSERT_FALSE(section.empty()) << m.name << " has no section";
    EXPECT_NE(section.find("\"method\":\"" + m.name + "\""), std::string::npos)
        << m.name << " has no example";
    for (const proto::ParamSpec& p : m.params)
      EXPECT_NE(section.find("| `" + p.name + "` |"), std::string::npos) << m.name << "." << p.name;
  }
  // No section for a method that does not exist.
  for (std::size_t at = doc.find("\n### "); at != std::string::npos;
       at = doc.find("\n### ", at + 1)) {
    const std::string name = doc.substr(at + 5, doc.find('\n', at + 5) - at - 5);
    EXPECT_NE(server::find_served_method(name), nullptr) << "documented but not served: " << name;
  }
}

std::string number_text(double v) {
  std::ostringstream text;
  text << v;
  return text.str();
}

// A parameter's row of its method's table, as proto/README.md writes it.
std::string table_row(const proto::ParamSpec& p) {
  std::string rule;
  auto add = [&](const std::string& part) { rule += (rule.empty() ? "" : ", ") + part; };
  if (p.type == proto::ParamType::array) {
    if (p.minimum) add("minItems " + number_text(*p.minimum));
    if (p.maximum) add("maxItems " + number_text(*p.maximum));
    std::string items = std::string("of ") + proto::to_string(p.items);
    if (p.item_minimum && p.item_maximum)
      items += " in " + number_text(*p.item_minimum) + "…" + number_text(*p.item_maximum);
    add(items);
  } else {
    if (p.minimum) add("minimum " + number_text(*p.minimum));
    if (p.maximum) add("maximum " + number_text(*p.maximum));
  }
  for (const std::string& c : p.choices) rule += (rule.empty() ? "" : " \\| ") + c;
  return "| `" + p.name + "` | " + proto::to_string(p.type) + " | " + (p.required ? "yes" : "") +
         " | " + (p.default_value.is_null() ? "" : p.default_value.dump()) + " | " + rule + " | " +
         p.description + " |";
}

// Each method's parameter table is the served definition, row for row: names, types, defaults,
// ranges and meanings (the DCH rows come from core's table), so the document cannot drift.
TEST(ProtocolDoc, ParameterTablesAreTheServedDefinitions) {
  const std::string doc = read_doc();
  for (const proto::MethodSpec& m : server::served_methods()) {
    if (m.params.empty()) continue;
    const std::string section = section_of(doc, m.name);
    std::string expected;
    for (const proto::ParamSpec& p : m.params) expected += table_row(p) + "\n";
    const auto start = section.find("|---|");
    ASSERT_NE(start, std::string::npos) << m.name << " has no parameter table";
    const auto first = section.find('\n', start) + 1;
    const auto end = section.find("\n\n", first);
    EXPECT_EQ(section.substr(first, end + 1 - first), expected) << m.name;
  }
}

TEST(ProtocolDoc, EveryExampleGetsTheDocumentedAnswer) {
  const std::string doc = read_doc();
  std::vector<std::pair<std::string, std::string>> examples;
  std::istringstream lines(doc);
  std::string pending;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("→ ", 0) == 0) pending = line.substr(std::string("→ ").size());
    if (line.rfind("← ", 0) == 0)
      examples.emplace_back(pending, line.substr(std::string("← ").size()));
  }
  ASSERT_GE(examples.size(), server::served_methods().size());

  ServerProcess server(make_temp_dir("doc"), {"--token", kToken});
  auto c = server.connect();
  std::map<std::string, int> checked;        // results compared with their schema, per method
  std::optional<client::RpcClient> watcher;  // opened late: it would show in server.health
  for (const auto& [request, response] : examples) {
    const json expected = json::parse(response);
    const json sent = json::parse(request, nullptr, false);
    // Job examples describe a finished job: wait for the sweep to end first.
    if (!sent.is_discarded() && sent.value("method", "").rfind("job.", 0) == 0) {
      if (!watcher) {
        watcher.emplace(server.endpoint(), 60.0);
        watcher->call("session.auth", {{"token", kToken}});
      }
      for (int i = 0; i < 3000; ++i) {
        const json s = watcher->call("job.status", {{"job", "job-1"}});
        if (s["state"] != "queued" && s["state"] != "running") break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    c.send_line(request);
    json actual;
    do {
      actual = json::parse(c.read_line());
    } while (!actual.contains("id"));  // skip notifications
    EXPECT_EQ(difference(expected, actual, "answer"), "")
        << "request: " << request << "\nanswer:  " << actual.dump();
    // The real result is what the OpenRPC document says it is.
    if (const auto* method =
            sent.is_discarded() ? nullptr : server::find_served_method(sent.value("method", ""));
        method && actual.contains("result")) {
      EXPECT_EQ(schema_mismatch(method->result_schema, actual["result"]), "")
          << method->name << ": " << actual["result"].dump().substr(0, 400);
      ++checked[method->name];
    }
  }
  // Every method's result was checked, but for those whose examples answer with an error (a
  // finished experiment's or benchmark's results and models are not part of the documented
  // session; the jobs' own tests check those).
  for (const proto::MethodSpec& m : server::served_methods())
    if (m.name != "experiment.results" && m.name != "benchmark.results" && m.name != "grasp.plan") {
      EXPECT_GT(checked[m.name], 0) << m.name << ": no example result was checked";
    }
}

}  // namespace
}  // namespace graspd::testing
