// `graspd benchmark` as a user runs it: the paper's objects (can and drill → the hammer), every
// planner's picks executed and tallied, the same picks and counts for any thread count, the
// upper bound above every planner, the report folder, a chosen subset of planners, a model
// given instead of training, and unseen test objects enforced.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "../common/benchmark_results.h"
#include "../common/file_text.h"
#include "graspd_command.h"

namespace {

namespace fs = std::filesystem;
using graspd::test::without_timings;
using nlohmann::json;

json results_in(const fs::path& dir) {
  return json::parse(graspd::test::file_text(dir / "results.json"));
}

void expect_a_tally(const json& t, std::size_t poses, std::size_t k, const std::string& name) {
  EXPECT_EQ(t["n_poses"], poses) << name;
  EXPECT_EQ(t["n_picks"], poses * k) << name;
  const double rate = t["success_at_k"];
  EXPECT_LE(t["success_at_k_ci"][0].get<double>(), rate) << name;
  EXPECT_GE(t["success_at_k_ci"][1].get<double>(), rate) << name;
  EXPECT_EQ(t["per_object"]["hammer"]["n_poses"], poses) << name;
}

TEST(BenchmarkCli, EveryPlannersPicksAreExecutedTheSameForAnyThreadCount) {
  const fs::path dir = fs::path(testing::TempDir()) / ("benchmark_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string args = "benchmark --rows dch,roll --top-k 3 --candidate-points 16";
  const CommandResult one = graspd(args + " --threads 1 --out " + (dir / "one").string());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const CommandResult two = graspd(args + " --threads 2 --out " + (dir / "two").string());
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NE(one.out.find("success@3"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("best candidate (bound)"), std::string::npos) << one.out;
  const json a = results_in(dir / "one");
  EXPECT_EQ(without_timings(a), without_timings(results_in(dir / "two")));
  for (const char* file :
       {"report.md", "report.html", "candidates.csv", "models/4_dch.model", "models/4_roll.model"})
    EXPECT_TRUE(fs::exists(dir / "one" / file)) << file;

  EXPECT_EQ(a["test_objects"], json::parse(R"(["hammer"])"));
  EXPECT_EQ(a["train_objects"], json::parse(R"(["can","drill"])"));
  EXPECT_EQ(a["configuration"]["top_k"], 3);
  const std::size_t poses = a["poses"].size();
  ASSERT_GT(poses, 0u);
  for (const json& pose : a["poses"]) {
    EXPECT_EQ(pose["object"], "hammer");
    EXPECT_EQ(pose["candidates"], 16 * 4);  // grasp points × the four rolls
  }
  const json& planners = a["planners"];
  for (const char* name : {"random", "antipodal", "model:dch", "antipodal+model:dch", "model:roll",
                           "antipodal+model:roll"})
    ASSERT_TRUE(planners.contains(name)) << name;
  const json& best = a["upper_bound"];
  expect_a_tally(best, poses, 3, "upper bound");
  EXPECT_FALSE(best.contains("plan_time_s"));
  for (const auto& [name, planner] : planners.items()) {
    expect_a_tally(planner, poses, 3, name);
    // No ranking of these candidates can beat the best candidate.
    EXPECT_LE(planner["pick_successes"], best["pick_successes"]) << name;
    EXPECT_LE(planner["top_successes"], best["top_successes"]) << name;
    for (const json& picks : planner["picks_per_pose"]) {
      ASSERT_EQ(picks.size(), 3u) << name;
      EXPECT_EQ(std::set<int>(picks.begin(), picks.end()).size(), 3u) << name << ": distinct";
      for (const json& c : picks) EXPECT_LT(c.get<int>(), 16 * 4) << name;
    }
    EXPECT_TRUE(planner["plan_time_s"].contains("p95")) << name;
  }
  // candidates.csv: a header and one line per executed candidate, its outcome last.
  const std::string csv = graspd::test::file_text(dir / "one" / "candidates.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), 1 + poses * 16 * 4);
  const std::string html = graspd::test::file_text(dir / "one" / "report.html");
  EXPECT_NE(html.find("<option value=\"model:dch\">"), std::string::npos);
  EXPECT_NE(html.find("scene-data"), std::string::npos);

  // The model the first run trained, given back: the same picks, and nothing trained.
  const CommandResult given =
      graspd("benchmark --model " + (dir / "one" / "models" / "4_dch.model").string() +
             " --planners model --top-k 3 --candidate-points 16 --out " + (dir / "given").string());
  ASSERT_EQ(given.exit_code, 0) << given.err;
  const json g = results_in(dir / "given");
  EXPECT_EQ(g["training_attempts"], 0);
  EXPECT_EQ(g["train_objects"], a["train_objects"]);  // read from the report beside the model
  ASSERT_EQ(g["planners"].size(), 1u) << g["planners"].dump();
  EXPECT_EQ(g["planners"]["model:dch"]["picks_per_pose"], planners["model:dch"]["picks_per_pose"]);
  EXPECT_FALSE(fs::exists(dir / "given" / "models"));
  EXPECT_EQ(given.err.find("another success model"), std::string::npos) << given.err;
  // Judged by another success model than its labels were: said.
  const CommandResult other =
      graspd("benchmark --model " + (dir / "one" / "models" / "4_dch.model").string() +
             " --planners model --top-k 1 --candidate-points 4 --poses 1 --success-model hold"
             " --out " +
             (dir / "other").string());
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_NE(other.err.find("learned labels judged by grasp_fix, and this benchmark judges its "
                           "picks by hold"),
            std::string::npos)
      << other.err;

  // Planners that need no model need no training.
  const CommandResult geometric =
      graspd("benchmark --planners random,antipodal --candidate-points 8 --out " +
             (dir / "geometric").string());
  ASSERT_EQ(geometric.exit_code, 0) << geometric.err;
  const json geo = results_in(dir / "geometric");
  EXPECT_EQ(geo["training_attempts"], 0);
  EXPECT_EQ(geo["planners"].size(), 2u);
  EXPECT_TRUE(geo["train_objects"].empty());
  fs::remove_all(dir);
}

// An object's candidates and random picks are its own: testing another object beside it
// changes nothing of its rows (leave one out and a joint test set see the same candidates).
TEST(BenchmarkCli, AnObjectsCandidatesDoNotDependOnTheOtherTestObjects) {
  const fs::path dir = fs::path(testing::TempDir()) / ("benchmark_own_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string args = " --planners random --candidate-points 4 --poses 1 --out ";
  for (const char* test : {"ycb/YcbBanana", "hammer,ycb/YcbBanana"}) {
    const CommandResult r =
        graspd(std::string("benchmark --test ") + test + args + (dir / test).string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const auto banana_rows = [](const fs::path& csv) {
    std::istringstream lines(graspd::test::file_text(csv));
    std::string rows;
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("YcbBanana,", 0) == 0) rows += line + "\n";
    return rows;
  };
  const std::string alone = banana_rows(dir / "ycb/YcbBanana" / "candidates.csv");
  EXPECT_FALSE(alone.empty());
  EXPECT_EQ(alone, banana_rows(dir / "hammer,ycb/YcbBanana" / "candidates.csv"));
  const json a = results_in(dir / "ycb/YcbBanana"), b = results_in(dir / "hammer,ycb/YcbBanana");
  const json& picks_alone = a["planners"]["random"]["picks_per_pose"];
  const json& picks_joint = b["planners"]["random"]["picks_per_pose"];
  ASSERT_EQ(b["poses"].back()["object"], "YcbBanana");
  EXPECT_EQ(picks_alone.back(), picks_joint.back());
  fs::remove_all(dir);
}

// Leave one out pools its folds planner by planner: every planner keeps its name, and each
// counts every fold's poses.
TEST(BenchmarkCli, LeaveOneOutPoolsEachPlannersFolds) {
  const fs::path dir = fs::path(testing::TempDir()) / ("benchmark_loo_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const CommandResult r = graspd(
      "benchmark --leave-one-out hammer,can --planners random,antipodal --candidate-points 4 "
      "--out " +
      dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json loo = results_in(dir);
  EXPECT_EQ(loo["test_objects"].size(), 2u);
  const std::size_t poses = loo["poses"].size();
  ASSERT_EQ(loo["planners"].size(), 2u) << loo["planners"].dump().substr(0, 300);
  for (const char* name : {"random", "antipodal"}) {
    ASSERT_TRUE(loo["planners"].contains(name)) << name;
    EXPECT_EQ(loo["planners"][name]["n_poses"], poses) << name;
    EXPECT_EQ(loo["planners"][name]["per_object"].size(), 2u) << name;
  }
  EXPECT_EQ(loo["upper_bound"]["n_poses"], poses);
  fs::remove_all(dir);
}

TEST(BenchmarkCli, WrongRequestsGetClearErrors) {
  CommandResult r = graspd("benchmark --train can,drill --test can");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("must be unseen"), std::string::npos) << r.err;
  r = graspd("benchmark --rows sift");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("unknown row 'sift'"), std::string::npos) << r.err;
  r = graspd("benchmark --top-k 0");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--top-k"), std::string::npos) << r.err;
  r = graspd("benchmark --planners random,magic");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("unknown planner 'magic'"), std::string::npos) << r.err;
  r = graspd("benchmark --model /nonexistent/4_dch.model");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("cannot read the model file"), std::string::npos) << r.err;
  r = graspd("benchmark --model " GRASPD_DATA_DIR "/clouds/milk.pcd");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("not named as the experiment names its models"), std::string::npos) << r.err;
  r = graspd("benchmark --model x/4_dch.model --train can --test hammer");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("'model' and 'train' exclude each other"), std::string::npos) << r.err;
}

}  // namespace
