// test_benchmark_job.cpp — the closed-loop benchmark as a server job: the numbers `graspd
// benchmark` gives in-process, its report folder in the data directory, graspctl's table, a
// cancel that ends it, and a model an experiment job trained, named by its id, used instead of
// training (the same picks as the command given that model's file); grasp.execute.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "../common/benchmark_results.h"
#include "../common/file_text.h"
#include "proto/base64.h"
#include "proto/methods.h"
#include "result_schema.h"
#include "server_process.h"

namespace graspd::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::without_timings;

TEST(BenchmarkJob, GivesTheCommandsResultsAndACancelEndsIt) {
  const std::string dir = make_temp_dir("benchmark_job");
  ServerProcess server(dir, {"--workers", "2"});
  auto c = server.connect();
  const std::string job =
      c.call("benchmark.start", {{"rows", {"roll"}}, {"top_k", 2}, {"candidate_points", 8}})["job"];
  const json status = wait_for_job(c, job);
  ASSERT_EQ(status["state"], "succeeded") << status.dump();
  json served = c.call("benchmark.results", {{"job", job}});
  EXPECT_EQ(schema_mismatch(proto::find_method("benchmark.results")->result_schema, served), "");
  EXPECT_EQ(served["report_dir"], "reports/" + job + "-benchmark-seed1");
  const fs::path report = fs::path(dir) / served["report_dir"].get<std::string>();
  for (const char* file : {"results.json", "report.md", "report.html", "candidates.csv",
                           "models/4_roll.model", "job.json"})
    EXPECT_TRUE(fs::exists(report / file)) << file;
  const std::string local = dir + "/local";
  const auto [code, out] =
      run_command(std::string(GRASPD_BINARY) +
                  " benchmark --rows roll --top-k 2 --candidate-points 8 --out " + local);
  ASSERT_EQ(code, 0) << out;
  const json in_process = json::parse(test::file_text(fs::path(local) / "results.json"));
  EXPECT_EQ(without_timings(served["results"]), without_timings(in_process));
  EXPECT_TRUE(served["results"]["planners"].contains("antipodal+model:roll"));
  EXPECT_EQ(test::file_text(report / "candidates.csv"),
            test::file_text(fs::path(local) / "candidates.csv"));
  // graspctl runs it too and prints its table.
  const auto [ctl_code, ctl_out] =
      run_command(std::string(GRASPCTL_BINARY) + " --data-dir " + dir +
                  " benchmark --rows roll --top-k 2 --candidate-points 8");
  ASSERT_EQ(ctl_code, 0) << ctl_out;
  EXPECT_NE(ctl_out.find("success@2"), std::string::npos) << ctl_out;
  EXPECT_NE(ctl_out.find("best candidate"), std::string::npos) << ctl_out;
  EXPECT_NE(ctl_out.find("report in DATA_DIR/reports/job-2-benchmark-seed1"), std::string::npos)
      << ctl_out;

  const std::string long_job =
      c.call("benchmark.start", {{"rows", {"dch"}}, {"candidate_points", 200}})["job"];
  // Its one task says how far it has come: job.status's task_progress, between 0 and 1.
  json running;
  for (int i = 0; i < 6000; ++i) {
    running = c.call("job.status", {{"job", long_job}});
    if (running.contains("task_progress")) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(running.contains("task_progress")) << running.dump();
  EXPECT_EQ(schema_mismatch(proto::find_method("job.status")->result_schema, running), "");
  EXPECT_GT(running["task_progress"].get<double>(), 0.0);
  EXPECT_LT(running["task_progress"].get<double>(), 1.0);
  c.call("job.cancel", {{"job", long_job}});
  const json cancelled = wait_for_job(c, long_job);
  EXPECT_EQ(cancelled["state"], "cancelled") << cancelled.dump();
  try {
    c.call("benchmark.results", {{"job", long_job}});
    ADD_FAILURE() << "a cancelled benchmark has no results";
  } catch (const proto::RpcError& e) {
    EXPECT_NE(std::string(e.what()).find("cancelled"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(fs::path(dir) / "reports" / (long_job + "-benchmark-seed1")));
  EXPECT_EQ(c.call("server.health")["status"], "ok");
}

TEST(BenchmarkJob, AStoredModelPlansInsteadOfTraining) {
  const std::string dir = make_temp_dir("benchmark_model");
  ServerProcess server(dir, {"--workers", "2"});
  auto c = server.connect();
  try {
    c.call("benchmark.start", {{"model", "job-1/4_roll"}});
    ADD_FAILURE() << "no such model yet";
  } catch (const proto::RpcError& e) {
    EXPECT_EQ(e.code(), proto::ErrorCode::not_found) << e.what();
    EXPECT_NE(std::string(e.what()).find("model.list"), std::string::npos) << e.what();
  }
  const std::string experiment =
      c.call("experiment.start", {{"rows", {"roll"}}, {"bootstrap", 20}})["job"];
  ASSERT_EQ(wait_for_job(c, experiment)["state"], "succeeded");
  const std::string job = c.call(
      "benchmark.start",
      {{"model", experiment + "/4_roll"}, {"planners", {"model"}}, {"candidate_points", 6}})["job"];
  ASSERT_EQ(wait_for_job(c, job)["state"], "succeeded");
  const json served = c.call("benchmark.results", {{"job", job}})["results"];
  EXPECT_EQ(served["training_attempts"], 0);
  EXPECT_EQ(served["planners"].size(), 1u);
  EXPECT_EQ(served["train_objects"], json::parse(R"(["can","drill"])"));
  // The same model's file, given to the command: the same picks.
  const fs::path file =
      fs::path(dir) / "reports" / (experiment + "-paper-seed1") / "models" / "4_roll.model";
  const std::string local = dir + "/local";
  const auto [code, out] =
      run_command(std::string(GRASPD_BINARY) + " benchmark --model " + file.string() +
                  " --planners model --candidate-points 6 --out " + local);
  ASSERT_EQ(code, 0) << out;
  const json in_process = json::parse(test::file_text(fs::path(local) / "results.json"));
  EXPECT_EQ(served["planners"]["model:roll"]["picks_per_pose"],
            in_process["planners"]["model:roll"]["picks_per_pose"]);
  EXPECT_EQ(served["poses"], in_process["poses"]);
  // A model and training objects together are refused at once.
  try {
    c.call("benchmark.start",
           {{"model", experiment + "/4_roll"}, {"train", {"can"}}, {"test", {"hammer"}}});
    ADD_FAILURE() << "model and train together";
  } catch (const proto::RpcError& e) {
    EXPECT_NE(std::string(e.what()).find("exclude each other"), std::string::npos) << e.what();
  }
}

// A user's own grasps executed by the server: the records `graspd execute` gives, the sensed
// cloud on request, and an object outside the objects folder refused.
TEST(GraspExecute, GivesTheCommandsRecordsAndTheCloud) {
  const std::string dir = make_temp_dir("grasp_execute");
  ServerProcess server(dir, {"--workers", "2"});
  auto c = server.connect();
  const json served = c.call("grasp.execute", {{"object", "hammer"},
                                               {"pose", "lying"},
                                               {"points", {486, 129}},
                                               {"angles_deg", {0, 90}},
                                               {"with_cloud", true}});
  EXPECT_EQ(schema_mismatch(proto::find_method("grasp.execute")->result_schema, served), "");
  const std::string local = dir + "/local.json";
  const auto [code, out] =
      run_command(std::string(GRASPD_BINARY) +
                  " execute --object hammer --pose lying --points 486,129 --angles-deg 0,90 "
                  "--out " +
                  local);
  ASSERT_EQ(code, 0) << out;
  const json in_process = json::parse(test::file_text(local));
  ASSERT_EQ(served["records"].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    json a = served["records"][i], b = in_process["records"][i];
    for (json* r : {&a, &b}) r->erase("graspd_version");
    EXPECT_EQ(a, b) << i;
  }
  const std::size_t points = served["cloud_points"];
  EXPECT_EQ(proto::decode_float32(served["points_base64"].get<std::string>()).size(), 3 * points);
  EXPECT_EQ(proto::decode_float32(served["normals_base64"].get<std::string>()).size(), 3 * points);
  for (const json& params :
       {json{{"object", "/etc/hostname"}, {"points", {1}}}, json{{"object", "hammer"}},
        json{{"object", "hammer"}, {"pose", "sideways"}, {"points", {1}}}}) {
    try {
      c.call("grasp.execute", params);
      ADD_FAILURE() << params.dump();
    } catch (const proto::RpcError& e) {
      EXPECT_EQ(e.code(), proto::ErrorCode::invalid_params) << e.what();
    }
  }
  EXPECT_EQ(c.call("server.health")["status"], "ok");
}

}  // namespace
}  // namespace graspd::testing
