// server_commands.cpp — graspctl info, health, discover and call: the server's own methods and
// the escape hatch that calls any method with JSON parameters.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>

#include "clients/graspctl/commands.h"

namespace graspd::graspctl {

using nlohmann::json;

void add_server_commands(CLI::App& app, const Options& o, Action& action) {
  app.add_subcommand("info", "version, cores, limits, uptime")->callback([&o, &action] {
    action = [&o] {
      emit(o, open(o)->call("server.info"), [](const json& r) {
        std::printf("graspd %s (protocol %s), pid %ld, %d workers on %d cores, up %.1f s\n",
                    r.value("version", "").c_str(), r.value("protocol_version", "").c_str(),
                    r["pid"].get<long>(), r["workers"].get<int>(), r["cores"].get<int>(),
                    r["uptime_s"].get<double>());
        for (const auto& [k, v] : r["limits"].items())
          std::printf("  %-28s %s\n", k.c_str(), v.dump().c_str());
      });
      return 0;
    };
  });

  // Exit 0 only when the server answers, is not stopping and can write its store: what a
  // container's HEALTHCHECK and a monitoring probe need.
  app.add_subcommand("health", "liveness and load (exit 1 unless status and storage are ok)")
      ->callback([&o, &action] {
        action = [&o] {
          const json r = open(o)->call("server.health");
          emit(o, r, [](const json& h) {
            std::printf("%s: %zu connections, %zu objects, %zu queued and %zu running jobs\n",
                        h.value("status", "").c_str(), h["connections"].get<std::size_t>(),
                        h["objects"].get<std::size_t>(), h["jobs"]["queued"].get<std::size_t>(),
                        h["jobs"]["running"].get<std::size_t>());
            if (h.value("storage", "ok") != "ok")
              std::printf("storage: %s\n", h.value("storage", "").c_str());
          });
          return r.value("status", "") == "ok" && r.value("storage", "ok") == "ok" ? 0 : 1;
        };
      });

  app.add_subcommand("discover", "the OpenRPC document")->callback([&o, &action] {
    action = [&o] {
      emit(o, open(o)->call("rpc.discover"), [](const json& r) {
        for (const json& m : r["methods"])
          std::printf("%-20s %s\n", m.value("name", "").c_str(), m.value("summary", "").c_str());
      });
      return 0;
    };
  });

  struct CallArgs {
    std::string method, params = "{}";
  };
  auto args = std::make_shared<CallArgs>();
  auto* call =
      app.add_subcommand("call", "call any method with JSON parameters; prints the JSON result");
  call->add_option("method", args->method)->required();
  call->add_option("params", args->params, "a JSON object");
  call->callback([&o, &action, args] {
    const json params = json::parse(args->params, nullptr, false);
    if (params.is_discarded()) throw CLI::ValidationError("params is not valid JSON");
    action = [&o, args, params] {
      std::cout << open(o)->call(args->method, params).dump(2) << '\n';
      return 0;
    };
  });
}

}  // namespace graspd::graspctl
