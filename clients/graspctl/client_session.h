// client_session.h — what graspctl's subcommands share: the connection options, opening a
// session, following a job with a progress bar, and printing a result as text or JSON.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "clients/rpc/rpc_client.h"

namespace graspd::graspctl {

struct Options {
  std::string connect, data_dir, token;
  bool json_output = false;
  double timeout_s = 0.0;
};

// Connects (--connect, else $GRASPD_CONNECT, else DIR/server.json, else 127.0.0.1:7350) and
// authenticates when a token is given. Throws client::ConnectionError.
std::unique_ptr<client::RpcClient> open(const Options& o);

void print_job(const nlohmann::json& status);

// --physics NAME=VALUE flags as a request's `physics` overrides: a whole number, a number,
// true/false or else the text (the server checks the names and values against its table).
// Throws std::invalid_argument for an assignment without a name.
nlohmann::json physics_overrides(const std::vector<std::string>& assignments);

// Prints a progress bar (on a terminal, unless quiet) until the job ends; returns its final
// status.
nlohmann::json follow(client::RpcClient& client, const std::string& job, bool quiet);

// A job start's `warnings` (physics overrides that change no outcome) on stderr, as notes.
void print_start_warnings(const nlohmann::json& started);

// Starts a job with `start_method` and, unless `no_wait`, follows it to its end. Returns the job
// id once it has succeeded; otherwise prints what there is to print (the id and state with
// no_wait, the final status of a job that did not succeed), sets `exit_code` (0 or 4) and
// returns "". Prints the start's warnings (print_start_warnings).
std::string start_and_follow(const Options& o, client::RpcClient& client,
                             const std::string& start_method, const nlohmann::json& params,
                             bool no_wait, int& exit_code, nlohmann::json* final_status = nullptr);

// The JSON result with --json, else human(result).
void emit(const Options& o, const nlohmann::json& result,
          const std::function<void(const nlohmann::json&)>& human);

}  // namespace graspd::graspctl
