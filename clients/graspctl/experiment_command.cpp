// experiment_command.cpp — graspctl experiment, models and plan: the paper's experiment as a
// server job, and the classifiers it trained used as a grasp planner.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>

#include "clients/graspctl/commands.h"
#include "proto/experiment_answer.h"
#include "proto/request_flags.h"
#include "proto/requests.h"

namespace graspd::graspctl {

using nlohmann::json;

namespace {

// The AUC table of an experiment's results.json: a row per experiment, a column per feature
// row, the bootstrap interval of DCH beside it.
void print_auc_table(const json& results) {
  const json& experiments = results["experiments"];
  if (experiments.empty()) return;
  // The paper's four first, then the other rows in the report's order.
  std::vector<std::string> rows;
  for (const char* row :
       {"dch", "shot", "spin", "fpfh", "shot+roll", "spin+roll", "fpfh+roll", "roll"})
    if (experiments[0]["descriptors"].contains(row)) rows.push_back(row);
  std::printf("%-8s", "AUC");
  for (const std::string& row : rows) std::printf(" %10s", row.c_str());
  std::printf("   dch 95%% CI\n");
  for (const json& e : experiments) {
    std::printf("%-8s", e.value("name", "").c_str());
    for (const std::string& row : rows)
      std::printf(" %10.3f", e["descriptors"][row]["auc"].get<double>());
    if (e["descriptors"].contains("dch"))
      std::printf("   %.3f–%.3f", e["descriptors"]["dch"]["auc_ci"][0].get<double>(),
                  e["descriptors"]["dch"]["auc_ci"][1].get<double>());
    std::printf("\n");
  }
}

// The request's flags come from its table (proto/requests.h): exactly experiment.start's.
struct ExperimentArgs {
  proto::RequestFlags request;
  std::vector<std::string> physics;  // NAME=VALUE overrides
  double smooth_sigma_m = 0.0, smooth_radius_m = 0.0;
  bool no_wait = false;
  std::string key;
};

}  // namespace

void add_experiment_command(CLI::App& app, const Options& o, Action& action) {
  auto args = std::make_shared<ExperimentArgs>();
  auto* cmd = app.add_subcommand("experiment",
                                 "run the paper's experiment on the server; print the AUC table");
  args->request.add(*cmd, proto::experiment_request_table(), /*server_fields=*/true);
  cmd->add_option("--smooth-sigma-m", args->smooth_sigma_m,
                  "smooth the sensed clouds: Gaussian sigma in metres")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--smooth-radius-m", args->smooth_radius_m,
                  "smoothing neighbourhood in metres (default 2 x sigma)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--physics", args->physics,
                  "a simulation parameter override NAME=VALUE (success_model=hold, …; repeatable)");
  cmd->add_option("--key", args->key, "client key: retrying with it does not start a second job");
  cmd->add_flag("--no-wait", args->no_wait, "print the job id and return");
  cmd->callback([&o, &action, args] {
    action = [&o, args] {
      json p = args->request.given();
      if (args->smooth_sigma_m > 0.0) {
        p["smoothing"] = {{"sigma_m", args->smooth_sigma_m}};
        if (args->smooth_radius_m > 0.0) p["smoothing"]["radius_m"] = args->smooth_radius_m;
      }
      if (!args->physics.empty()) p["physics"] = physics_overrides(args->physics);
      if (!args->key.empty()) p["client_key"] = args->key;
      auto client = open(o);
      const auto start = std::chrono::steady_clock::now();
      int code = 0;
      json status;
      const std::string job =
          start_and_follow(o, *client, "experiment.start", p, args->no_wait, code, &status);
      if (job.empty()) return code;
      const json outcome = client->call("experiment.results", {{"job", job}});
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      emit(o, outcome, [&](const json& r) {
        print_auc_table(r["results"]);
        if (const std::string a = proto::experiment_answer_text(r["results"]); !a.empty())
          std::printf("\n%s", a.c_str());
        std::string where = r.value("report_dir", "");
        if (!o.data_dir.empty()) where = o.data_dir + "/" + where;
        std::printf("%s: %zu attempts and the learning in %.0f s; report in %s/report.html\n",
                    job.c_str(), status["total"].get<std::size_t>() - 1, seconds, where.c_str());
        for (const json& note : r.value("notes", json::array()))
          std::printf("note: %s\n", note.get<std::string>().c_str());
      });
      return 0;
    };
  });
}

void add_model_commands(CLI::App& app, const Options& o, Action& action) {
  app.add_subcommand("models", "the classifiers finished experiments trained")
      ->callback([&o, &action] {
        action = [&o] {
          emit(o, open(o)->call("model.list"), [](const json& r) {
            if (r["models"].empty())
              std::printf(
                  "no models yet: a finished experiment job trains them (graspctl experiment)\n");
            for (const json& m : r["models"])
              std::printf(
                  "%-16s row %-10s trained on %s angles, dim %d, C %g, gamma %g, CV AUC %.3f\n",
                  m.value("model", "").c_str(), m.value("row", "").c_str(),
                  m.value("train_angles", "").c_str(), m.value("dim", 0), m.value("c", 0.0),
                  m.value("gamma", 0.0), m.value("cv_auc", 0.0));
          });
          return 0;
        };
      });
  add_plan_command(app, o, action);
}

namespace {

void print_plan(const json& r) {
  for (const json& warning : r.value("warnings", json::array()))
    std::printf("warning: %s\n", warning.get<std::string>().c_str());
  if (r.contains("support"))
    std::printf("support plane %s (%zu points on it)\n",
                r["support"]["found"].get<bool>() ? "found and left out" : "not found",
                r["support"]["inliers"].get<std::size_t>());
  std::printf("%zu candidates scored with %s (%s); best first, no two alike:\n",
              r["count"].get<std::size_t>(), r.value("model", "").c_str(),
              r.value("row", "").c_str());
  for (const json& b : r["best"]) {
    const json& at = b["position"];
    const json& in = b["approach"];
    std::printf(
        "  point %-8ld roll %6.1f deg  score %+.4f  at (%.3f, %.3f, %.3f) m  approach "
        "(%+.2f, %+.2f, %+.2f)\n",
        b["point"].get<long>(), b["angle_deg"].get<double>(), b["score"].get<double>(),
        at[0].get<double>(), at[1].get<double>(), at[2].get<double>(), in[0].get<double>(),
        in[1].get<double>(), in[2].get<double>());
  }
}

}  // namespace

void add_plan_command(CLI::App& app, const Options& o, Action& action) {
  struct PlanArgs {
    std::string model, object;
    std::vector<std::int64_t> points;
    bool all_points = false;
    std::vector<double> angles;
    int top = 3;
    bool object_only = false;
    double spacing_m = 0.0, distinct_m = -1.0;
  };
  auto args = std::make_shared<PlanArgs>();
  auto* plan = app.add_subcommand(
      "plan", "rank candidate grasps (cloud points x rolls) on a cloud object with a model");
  plan->add_option("model", args->model, "model id (graspctl models)")->required();
  plan->add_option("object", args->object, "cloud object id")->required();
  auto* points =
      plan->add_option("--points", args->points, "candidate point indices I,J,K (file indices)")
          ->delimiter(',');
  plan->add_flag("--all", args->all_points, "every point of the cloud is a candidate")
      ->excludes(points);
  plan->add_option("--angle-deg", args->angles, "rolls in degrees (default 0,45,90,135)")
      ->delimiter(',');
  plan->add_option("--top", args->top, "how many of the best to print")->check(CLI::Range(1, 1000));
  plan->add_flag("--object-only", args->object_only,
                 "leave the support plane (the table) out: plan on the object alone");
  plan->add_option("--spacing", args->spacing_m,
                   "metres: one candidate point per cube of this edge (0: every point)")
      ->check(CLI::Range(0.0, 1.0));
  plan->add_option("--distinct", args->distinct_m,
                   "metres: no two best picks this close at a like roll (default 0.02; 0: off)")
      ->check(CLI::Range(0.0, 1.0));
  plan->callback([&o, &action, args] {
    if (args->points.empty() && !args->all_points)
      throw CLI::ValidationError("give --points I,J,K or --all");
    action = [&o, args] {
      json p = {{"model", args->model}, {"object", args->object}, {"top_k", args->top}};
      if (args->all_points)
        p["all_points"] = true;
      else
        p["points"] = args->points;
      if (!args->angles.empty()) p["angles_deg"] = args->angles;
      if (args->object_only) p["object_only"] = true;
      if (args->spacing_m > 0.0) p["spacing_m"] = args->spacing_m;
      if (args->distinct_m >= 0.0) p["distinct_m"] = args->distinct_m;
      emit(o, open(o)->call("grasp.plan", p), print_plan);
      return 0;
    };
  });
}

}  // namespace graspd::graspctl
