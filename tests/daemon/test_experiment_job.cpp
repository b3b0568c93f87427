// test_experiment_job.cpp — the paper's experiment as a server job: killed halfway and resumed,
// it gives the same results.json as `graspd experiment` in-process; its report and models land
// in the data directory; graspctl prints the AUC table; noise, smoothing and physics overrides
// give the same results as the command line's flags; wrong requests get clear errors.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "../common/file_text.h"
#include "proto/base64.h"
#include "proto/methods.h"
#include "result_schema.h"
#include "server_process.h"

namespace graspd::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const json kParams = {{"rows", {"dch", "roll"}}, {"bootstrap", 200}};

TEST(ExperimentJob, KilledHalfwayItResumesToTheInProcessResults) {
  const std::string dir = make_temp_dir("experiment_job");
  {
    ServerProcess server(dir, {"--workers", "2"});
    auto c = server.connect();
    const std::string job = c.call("experiment.start", kParams)["job"];
    for (int i = 0; i < 6000; ++i) {
      const json s = c.call("job.status", {{"job", job}});
      if (s["done"].get<int>() >= 60) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    // Not finished: the learning cannot have started (it needs every attempt).
    EXPECT_THROW(c.call("experiment.results", {{"job", job}}), proto::RpcError);
    server.kill_hard();
  }
  ServerProcess restarted(dir, {"--workers", "2"});
  auto c = restarted.connect(300.0);
  const json status = wait_for_job(c, "job-1");
  ASSERT_EQ(status["state"], "succeeded") << status.dump();
  EXPECT_NE(restarted.log().find("resuming job-1"), std::string::npos);
  const json outcome = c.call("experiment.results", {{"job", "job-1"}});
  EXPECT_EQ(schema_mismatch(proto::find_method("experiment.results")->result_schema, outcome), "");
  EXPECT_EQ(outcome["report_dir"], "reports/job-1-paper-seed1");  // the job's own folder
  const fs::path report = fs::path(dir) / "reports" / "job-1-paper-seed1";
  for (const char* file : {"results.json", "report.md", "report.html", "attempts.csv",
                           "roc_4to5.svg", "models/4_dch.model", "models/5_roll.model"})
    EXPECT_TRUE(fs::exists(report / file)) << file;
  EXPECT_EQ(outcome["models"].size(), 4u);  // 2 training angle sets × 2 rows

  // The same experiment in-process.
  const std::string local = dir + "_local";
  const auto [code, out] =
      run_command(std::string(GRASPD_BINARY) +
                  " experiment --rows dch,roll --bootstrap 200 --out " + local + " 2>/dev/null");
  ASSERT_EQ(code, 0) << out;
  const json in_process = json::parse(test::file_text(fs::path(local) / "results.json"));
  EXPECT_EQ(outcome["results"], in_process);
  EXPECT_EQ(test::file_text(report / "results.json"),
            test::file_text(fs::path(local) / "results.json"));
  EXPECT_EQ(test::file_text(report / "models" / "4_dch.model"),
            test::file_text(fs::path(local) / "models" / "4_dch.model"));

  // The models live in the store and score new candidates.
  const json models = c.call("model.list")["models"];
  ASSERT_EQ(models.size(), 4u);
  EXPECT_EQ(models[0]["model"], "job-1/4_dch");
  EXPECT_EQ(models[0]["dim"], 72);
  const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
  const std::string cloud = c.call("cloud.capture", {{"object", can}})["object"];
  const json dch =
      c.call("grasp.plan",
             {{"model", "job-1/4_dch"}, {"object", cloud}, {"all_points", true}, {"top_k", 5}});
  EXPECT_EQ(schema_mismatch(proto::find_method("grasp.plan")->result_schema, dch), "");
  const json points = dch["points"];  // the captured cloud's pixel indices, increasing
  ASSERT_GT(points.size(), 100u);
  ASSERT_EQ(dch["scores"].size(), 4 * points.size());  // every point × the 4 default rolls
  ASSERT_EQ(dch["best"].size(), 5u);
  for (std::size_t i = 1; i < 5; ++i)
    EXPECT_GE(dch["best"][i - 1]["score"].get<double>(), dch["best"][i]["score"].get<double>());
  for (const json& b : dch["best"]) {
    EXPECT_EQ(b["position"].size(), 3u);
    EXPECT_NEAR(std::hypot(b["approach"][0].get<double>(), b["approach"][1].get<double>(),
                           b["approach"][2].get<double>()),
                1.0, 1e-5);
  }
  // The whole frame on the object alone, thinned to 1 cm: few candidates, none on the table,
  // and five best picks of which no two are near-copies.
  const json frame = c.call("grasp.plan", {{"model", "job-1/4_dch"},
                                           {"object", cloud},
                                           {"all_points", true},
                                           {"object_only", true},
                                           {"spacing_m", 0.01},
                                           {"top_k", 5}});
  EXPECT_EQ(schema_mismatch(proto::find_method("grasp.plan")->result_schema, frame), "");
  EXPECT_TRUE(frame["support"]["found"].get<bool>());
  EXPECT_GT(frame["points"].size(), 20u);
  EXPECT_LT(frame["points"].size(), points.size() / 50) << "the table's points are left out";
  ASSERT_EQ(frame["best"].size(), 5u);
  for (std::size_t i = 0; i < 5; ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const json &a = frame["best"][i], &b = frame["best"][j];
      const double apart =
          std::hypot(a["position"][0].get<double>() - b["position"][0].get<double>(),
                     a["position"][1].get<double>() - b["position"][1].get<double>(),
                     a["position"][2].get<double>() - b["position"][2].get<double>());
      EXPECT_TRUE(apart >= 0.02 || a["angle_deg"] != b["angle_deg"]) << i << " copies " << j;
    }
  // An index means the point descriptor.compute means: the best ones, given back, score the same.
  const json best0 = dch["best"][0], best1 = dch["best"][1];
  const json again = c.call("grasp.plan", {{"model", "job-1/4_dch"},
                                           {"object", cloud},
                                           {"points", {best1["point"], best0["point"]}},
                                           {"angles_deg", {best0["angle_deg"]}}});
  EXPECT_EQ(again["points"], json({best1["point"], best0["point"]}));
  EXPECT_EQ(again["scores"][1], best0["score"]);  // point-major: the second point's only roll
  EXPECT_EQ(again["best"][0]["score"], best0["score"]);  // nothing scores above the best
  EXPECT_EQ(
      c.call("descriptor.compute", {{"object", cloud}, {"points", {best0["point"]}}})["count"], 1);
  // A pixel that saw nothing is no point of the cloud, in either method.
  std::int64_t missing = 0;
  while (missing < static_cast<std::int64_t>(points.size()) && points[missing] == missing)
    ++missing;
  for (const char* method : {"grasp.plan", "descriptor.compute"})
    EXPECT_THROW(
        c.call(method, {{"model", "job-1/4_dch"}, {"object", cloud}, {"points", {missing}}}),
        proto::RpcError)
        << method;
  // The roll model sees only the roll: the same score at every point for one angle.
  const json roll = c.call("grasp.plan", {{"model", "job-1/4_roll"},
                                          {"object", cloud},
                                          {"points", {points[0], points[50], points[100]}}});
  for (std::size_t a = 0; a < 4; ++a) {
    EXPECT_EQ(roll["scores"][a], roll["scores"][4 + a]);
    EXPECT_EQ(roll["scores"][a], roll["scores"][8 + a]);
  }
  EXPECT_NE(roll["scores"][0], roll["scores"][2]);  // 0° and 90° differ
  EXPECT_THROW(c.call("grasp.plan", {{"model", "job-1/4_dch"}, {"object", can}, {"points", {0}}}),
               proto::RpcError);  // a mesh, not a cloud

  // A point without a normal (NaN, PCL's mark) scores null; every other candidate is scored.
  std::vector<float> grid_points, grid_normals;
  for (float i = 0; i < 15; ++i)
    for (float k = 0; k < 15; ++k) {
      grid_points.insert(grid_points.end(), {0.004f * i, 0.004f * k, 0.0f});
      grid_normals.insert(grid_normals.end(), {0.0f, 0.0f, 1.0f});
    }
  for (int axis = 0; axis < 3; ++axis) grid_normals[3 * 7 + axis] = std::nanf("");
  const std::string plate =
      c.call("object.submit", {{"type", "cloud"},
                               {"points_base64", proto::encode_float32(grid_points)},
                               {"normals_base64", proto::encode_float32(grid_normals)}})["id"];
  const json nan_plan =
      c.call("grasp.plan", {{"model", "job-1/4_dch"}, {"object", plate}, {"all_points", true}});
  ASSERT_EQ(nan_plan["scores"].size(), 4u * 225u);
  for (std::size_t k = 0; k < nan_plan["scores"].size(); ++k)
    EXPECT_EQ(nan_plan["scores"][k].is_null(), k / 4 == 7) << k;
  EXPECT_FALSE(nan_plan.contains("warnings")) << nan_plan["warnings"].dump();
  // The same plate in millimetres: planned, and said to be at the wrong scale.
  std::vector<float> millimetres = grid_points;
  for (float& v : millimetres) v *= 1000.0f;
  const std::string mm_plate =
      c.call("object.submit", {{"type", "cloud"},
                               {"points_base64", proto::encode_float32(millimetres)},
                               {"normals_base64", proto::encode_float32(grid_normals)}})["id"];
  const json mm_plan =
      c.call("grasp.plan", {{"model", "job-1/4_dch"}, {"object", mm_plate}, {"all_points", true}});
  ASSERT_TRUE(mm_plan.contains("warnings")) << mm_plan.dump().substr(0, 300);
  EXPECT_NE(mm_plan["warnings"][0].get<std::string>().find("millimetres"), std::string::npos)
      << mm_plan["warnings"];

  // graspctl shows it as a user would see it.
  const auto [ctl_code, ctl_out] =
      run_command(std::string(GRASPCTL_BINARY) + " --connect " + restarted.endpoint() +
                  " call experiment.results '{\"job\": \"job-1\"}'");
  EXPECT_EQ(ctl_code, 0);
  EXPECT_NE(ctl_out.find("\"report_dir\""), std::string::npos);
  const auto [plan_code, plan_out] =
      run_command(std::string(GRASPCTL_BINARY) + " --connect " + restarted.endpoint() +
                  " plan job-1/4_dch " + cloud + " --all --top 2");
  EXPECT_EQ(plan_code, 0) << plan_out;
  EXPECT_NE(plan_out.find(std::to_string(4 * points.size()) +
                          " candidates scored with job-1/4_dch (dch); best first"),
            std::string::npos)
      << plan_out;
  EXPECT_NE(plan_out.find("point " + std::to_string(best0["point"].get<long>())), std::string::npos)
      << plan_out;
  std::size_t best_lines = 0;
  for (std::size_t at = plan_out.find("  point "); at != std::string::npos;
       at = plan_out.find("  point ", at + 1))
    ++best_lines;
  EXPECT_EQ(best_lines, 2u) << plan_out;
  fs::remove_all(local);
}

TEST(ExperimentJob, NoiseSmoothingAndPhysicsOverridesGiveTheInProcessResultsToo) {
  // The options that change the data reach the job exactly as the command line's flags do.
  const std::string dir = make_temp_dir("experiment_job_options");
  ServerProcess server(dir, {"--workers", "2"});
  auto c = server.connect();
  const std::string job =
      c.call("experiment.start", {{"rows", {"roll"}},
                                  {"bootstrap", 50},
                                  {"seed", 2},
                                  {"noise", true},
                                  {"smoothing", {{"sigma_m", 0.004}, {"radius_m", 0.008}}},
                                  {"physics", {{"success_model", "hold"}}},
                                  {"report", "options"}})["job"];
  const json status = wait_for_job(c, job);
  ASSERT_EQ(status["state"], "succeeded") << status.dump();
  const std::string local = dir + "_local";
  const auto [code, out] =
      run_command(std::string(GRASPD_BINARY) +
                  " experiment --rows roll --bootstrap 50 --seed 2 --noise --smooth-sigma 0.004"
                  " --smooth-radius 0.008 --success-model hold --out " +
                  local + " 2>/dev/null");
  ASSERT_EQ(code, 0) << out;
  const fs::path report = fs::path(dir) / "reports" / "options";
  const std::string served = test::file_text(report / "results.json");
  EXPECT_EQ(served, test::file_text(fs::path(local) / "results.json"));
  EXPECT_EQ(test::file_text(report / "attempts.csv"),
            test::file_text(fs::path(local) / "attempts.csv"));
  const json results = json::parse(served);
  EXPECT_TRUE(results["configuration"]["noise"].get<bool>()) << results["configuration"].dump();
  EXPECT_EQ(results["configuration"]["physics"]["success_model"], "hold");
  fs::remove_all(local);
}

TEST(ExperimentJob, WrongRequestsGetClearErrors) {
  ServerProcess server(make_temp_dir("experiment_errors"), {"--workers", "1"});
  auto c = server.connect();
  const auto error_of = [&](const std::string& method, const json& params) {
    try {
      c.call(method, params);
    } catch (const proto::RpcError& e) {
      return std::to_string(static_cast<int>(e.code())) + " " + e.what();
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("experiment.start", {{"rows", {"sift"}}}).find("not a feature row"),
            std::string::npos);
  EXPECT_NE(error_of("experiment.start", {{"report", "../escape"}}).find("directory name"),
            std::string::npos);
  EXPECT_NE(error_of("experiment.start", {{"grid", "huge"}}).find("-32602"), std::string::npos);
  EXPECT_NE(error_of("experiment.start", {{"smoothing", json::object({{"sigma_m", -1}})}})
                .find("smoothing"),
            std::string::npos);
  EXPECT_NE(error_of("experiment.start",
                     {{"smoothing", json::object({{"sigma_m", 0.004}, {"width", 1}})}})
                .find("smoothing.width"),
            std::string::npos);
  EXPECT_NE(error_of("experiment.start", {{"learning_rate", 1}}).find("learning_rate"),
            std::string::npos)
      << error_of("experiment.start", {{"learning_rate", 1}});
  // Objects are named inside the server's objects folder, never by a path out of it.
  for (const char* outside : {"/etc", "../objects/hammer", "ycb/../../x"})
    EXPECT_NE(error_of("experiment.start", {{"train", {outside}}, {"test", {"hammer"}}})
                  .find("a path inside the objects folder"),
              std::string::npos)
        << outside;
  EXPECT_NE(error_of("experiment.start", {{"train", {"can"}}}).find("go together"),
            std::string::npos);
  EXPECT_NE(error_of("experiment.start", {{"leave_one_out", {"ycb/YcbPear"}}})
                .find("at least two objects"),
            std::string::npos);
  EXPECT_NE(error_of("experiment.start", {{"leave_one_out", {"../x", "can"}}})
                .find("a path inside the objects folder"),
            std::string::npos);
  EXPECT_NE(
      error_of("experiment.start", {{"leave_one_out", {"can", "drill"}}, {"test", {"hammer"}}})
          .find("replaces"),
      std::string::npos);
  EXPECT_NE(error_of("experiment.start", {{"train", {"ycb"}}, {"test", {"ycb/YcbPear"}}})
                .find("must be unseen"),
            std::string::npos);
  EXPECT_NE(error_of("sweep.start",
                     {{"paper_objects", {"ycb/YcbPear"}}, {"objects", {{{"object", "obj-1"}}}}})
                .find("go with 'paper'"),
            std::string::npos);
  EXPECT_NE(error_of("experiment.results", {{"job", "job-99"}}).find("-32002"), std::string::npos)
      << error_of("experiment.results", {{"job", "job-99"}});
  const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
  const std::string sweep =
      c.call("sweep.start", {{"objects", {{{"object", can}, {"points_per_pose", 1}}}}})["job"];
  EXPECT_NE(error_of("experiment.results", {{"job", sweep}}).find("not an experiment"),
            std::string::npos);
  EXPECT_EQ(c.call("server.health")["status"], "ok");
}

TEST(ExperimentJob, AnObjectSetFromTheObjectsFolderTrainsAndAnUnseenObjectTests) {
  ServerProcess server(make_temp_dir("experiment_ycb"), {"--workers", "2"});
  auto c = server.connect();
  const std::string job =
      c.call("experiment.start", {{"train", {"ycb/YcbFoamBrick", "ycb/YcbGelatinBox"}},
                                  {"test", {"ycb/YcbPottedMeatCan"}},
                                  {"rest_poses", 2},
                                  {"rows", {"dch"}},
                                  {"folds", 3},
                                  {"bootstrap", 50}})["job"];
  const json status = wait_for_job(c, job);
  ASSERT_EQ(status["state"], "succeeded") << status.dump();
  const json outcome = c.call("experiment.results", {{"job", job}});
  const json& results = outcome["results"];
  EXPECT_EQ(results["configuration"]["test_objects"], json::parse(R"(["YcbPottedMeatCan"])"));
  for (const auto& [set, objects] : results["data"].items()) {
    EXPECT_EQ(objects.size(), 3u) << set;
    EXPECT_TRUE(objects.contains("YcbGelatinBox")) << objects.dump();
  }
  EXPECT_GT(results["experiments"][0]["descriptors"]["dch"]["n_test"].get<int>(), 0);
  EXPECT_NE(server.log().find("YcbPottedMeatCan: "), std::string::npos) << "resting poses logged";
}

// Leave one out as a job: the report folder and results are the command line's, byte for byte.
TEST(ExperimentJob, LeaveOneOutAsAJobGivesTheInProcessResults) {
  const std::string dir = make_temp_dir("experiment_job_loo");
  ServerProcess server(dir, {"--workers", "2"});
  auto c = server.connect();
  const json objects = {"ycb/YcbFoamBrick", "ycb/YcbGelatinBox", "ycb/YcbPottedMeatCan"};
  const std::string job = c.call("experiment.start", {{"leave_one_out", objects},
                                                      {"rest_poses", 2},
                                                      {"rows", {"dch", "roll"}},
                                                      {"folds", 3},
                                                      {"bootstrap", 50}})["job"];
  const json status = wait_for_job(c, job);
  ASSERT_EQ(status["state"], "succeeded") << status.dump();
  const json outcome = c.call("experiment.results", {{"job", job}});
  EXPECT_EQ(outcome["report_dir"], "reports/" + job + "-paper-leave-one-out-seed1");
  EXPECT_TRUE(outcome["models"].empty());  // every fold trained its own
  ASSERT_EQ(outcome["results"]["leave_one_out"]["objects"].size(), 3u);
  const std::string local = dir + "_local";
  const auto [code, out] = run_command(
      std::string(GRASPD_BINARY) +
      " experiment --leave-one-out ycb/YcbFoamBrick,ycb/YcbGelatinBox,ycb/YcbPottedMeatCan"
      " --rest-poses 2 --rows dch,roll --folds 3 --bootstrap 50 --out " +
      local + " 2>/dev/null");
  ASSERT_EQ(code, 0) << out;
  const fs::path report = fs::path(dir) / outcome["report_dir"].get<std::string>();
  const std::string served = test::file_text(report / "results.json");
  EXPECT_EQ(served, test::file_text(fs::path(local) / "results.json"));
  EXPECT_EQ(json::parse(served), outcome["results"]);
  for (const char* file : {"report.md", "report.html"})
    EXPECT_EQ(test::file_text(report / file), test::file_text(fs::path(local) / file)) << file;
  fs::remove_all(local);
}

}  // namespace
}  // namespace graspd::testing
