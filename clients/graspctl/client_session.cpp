// client_session.cpp — see client_session.h.
#include "clients/graspctl/client_session.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace graspd::graspctl {

using client::RpcClient;
using nlohmann::json;

std::unique_ptr<RpcClient> open(const Options& o) {
  std::string endpoint = o.connect;
  if (endpoint.empty()) {
    if (const char* env = std::getenv("GRASPD_CONNECT"))
      endpoint = env;
    else if (!o.data_dir.empty())
      endpoint = graspd::client::endpoint_from_data_dir(o.data_dir);
    else
      endpoint = "127.0.0.1:7350";
  }
  auto client = std::make_unique<RpcClient>(endpoint, o.timeout_s);
  if (!o.token.empty()) client->call("session.auth", {{"token", o.token}});
  return client;
}

void print_job(const json& j) {
  const json& c = j["outcomes"];
  const std::string total = j["total"].is_null() ? "?" : std::to_string(j["total"].get<long>());
  std::printf("%-8s %-10s %6ld/%-6s success %ld  failed %ld  unfeasible %ld%s\n",
              j.value("job", "").c_str(), j.value("state", "").c_str(), j["done"].get<long>(),
              total.c_str(), c.value("success", 0L), c.value("failed", 0L),
              c.value("unfeasible", 0L),
              j.contains("error") ? ("  error: " + j["error"].get<std::string>()).c_str() : "");
}

json follow(RpcClient& client, const std::string& job, bool quiet) {
  const bool tty = isatty(STDERR_FILENO) && !quiet;
  json status = client.call("job.subscribe", {{"job", job}});
  auto draw = [&](const json& s) {
    if (!tty) return;
    const double total = s["total"].is_null() ? 0.0 : s["total"].get<double>();
    // A long task's own progress (the benchmark's one task) fills the bar as it goes.
    const double done = s["done"].get<double>() + s.value("task_progress", 0.0);
    const int width = 30, filled = total > 0 ? static_cast<int>(width * done / total) : 0;
    std::fprintf(stderr, "\r%s %-9s [%s%s] %.0f/%s", job.c_str(), s.value("state", "").c_str(),
                 std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - filled), '.').c_str(),
                 std::floor(done),
                 total > 0 ? std::to_string(static_cast<long>(total)).c_str() : "?");
    std::fflush(stderr);
  };
  auto finished = [](const json& s) {
    const std::string state = s.value("state", "");
    return state == "succeeded" || state == "failed" || state == "cancelled";
  };
  draw(status);
  while (!finished(status)) {
    if (auto n = client.wait_notification(1.0)) {
      if (n->value("method", "") == "job.progress" && (*n)["params"].value("job", "") == job)
        status = (*n)["params"];
    } else {
      status = client.call("job.status", {{"job", job}});  // a missed notification cannot stall us
    }
    draw(status);
  }
  if (tty) std::fprintf(stderr, "\n");
  return status;
}

void emit(const Options& o, const json& result, const std::function<void(const json&)>& human) {
  if (o.json_output)
    std::cout << result.dump(2) << '\n';
  else
    human(result);
}

// "time_step_s=0.002" as {"time_step_s": 0.002} (a number when it reads as one, else the
// text: the server checks the name and the value against its physics table).
nlohmann::json physics_overrides(const std::vector<std::string>& assignments) {
  using nlohmann::json;
  json out = json::object();
  for (const std::string& a : assignments) {
    const std::size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument("--physics takes NAME=VALUE, not '" + a + "'");
    const std::string name = a.substr(0, eq), value = a.substr(eq + 1);
    if (value == "true" || value == "false") {
      out[name] = value == "true";
      continue;
    }
    try {  // a whole number stays one: integer parameters take only those
      std::size_t used = 0;
      const long long whole = std::stoll(value, &used);
      if (used == value.size()) {
        out[name] = whole;
        continue;
      }
      const double number = std::stod(value, &used);
      if (used == value.size()) {
        out[name] = number;
        continue;
      }
    } catch (const std::exception&) {
    }
    out[name] = value;
  }
  return out;
}

void print_start_warnings(const json& started) {
  for (const json& warning : started.value("warnings", json::array()))
    std::fprintf(stderr, "note: %s\n", warning.get<std::string>().c_str());
}

std::string start_and_follow(const Options& o, RpcClient& client, const std::string& start_method,
                             const json& params, bool no_wait, int& exit_code, json* final_status) {
  const json started = client.call(start_method, params);
  print_start_warnings(started);
  const std::string job = started["job"];
  exit_code = 0;
  if (no_wait) {
    emit(o, started, [&](const json&) {
      std::printf("%s %s\n", job.c_str(), started.value("state", "").c_str());
    });
    return "";
  }
  const json status = follow(client, job, o.json_output);
  if (final_status) *final_status = status;
  if (status["state"] != "succeeded") {
    emit(o, status, print_job);
    exit_code = 4;
    return "";
  }
  return job;
}

}  // namespace graspd::graspctl
