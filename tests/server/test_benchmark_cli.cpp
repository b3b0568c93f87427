// `graspd benchmark` as a user runs it: the paper's objects (can and drill → the hammer), every
// planner's picks executed and tallied, the same picks and counts for any thread count, the
// oracle above every planner, and unseen test objects enforced.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "../common/file_text.h"
#include "graspd_command.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The result without its timings, which are the only thing allowed to differ between runs.
json without_timings(json result) {
  for (auto& [name, planner] : result["planners"].items()) planner.erase("planning_s");
  return result;
}

TEST(BenchmarkCli, EveryPlannersPicksAreExecutedTheSameForAnyThreadCount) {
  const fs::path dir = fs::path(testing::TempDir()) / ("benchmark_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string args = "benchmark --rows dch,roll --k 3 --candidate-points 16";
  const CommandResult one = graspd(args + " --threads 1 --out " + (dir / "one.json").string());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const CommandResult two = graspd(args + " --threads 2 --out " + (dir / "two.json").string());
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NE(one.out.find("success@3"), std::string::npos) << one.out;
  const json a = json::parse(graspd::test::file_text(dir / "one.json"));
  const json b = json::parse(graspd::test::file_text(dir / "two.json"));
  EXPECT_EQ(without_timings(a), without_timings(b));

  EXPECT_EQ(a["test_objects"], json::parse(R"(["hammer"])"));
  EXPECT_EQ(a["train_objects"], json::parse(R"(["can","drill"])"));
  const std::size_t poses = a["poses"].size();
  ASSERT_GT(poses, 0u);
  for (const json& pose : a["poses"]) {
    EXPECT_EQ(pose["object"], "hammer");
    EXPECT_EQ(pose["candidates"], 16 * 4);  // grasp points × the four rolls
  }
  const json& planners = a["planners"];
  for (const char* name : {"random", "antipodal", "model:dch", "antipodal+model:dch", "model:roll",
                           "antipodal+model:roll", "best candidate"})
    ASSERT_TRUE(planners.contains(name)) << name;
  const json& best = planners["best candidate"];
  for (const auto& [name, planner] : planners.items()) {
    EXPECT_EQ(planner["poses"], poses) << name;
    EXPECT_EQ(planner["picks"], poses * 3) << name;
    // No ranking of these candidates can beat the oracle.
    EXPECT_LE(planner["pick_successes"], best["pick_successes"]) << name;
    EXPECT_LE(planner["top_successes"], best["top_successes"]) << name;
    const double rate = planner["success_at_k"];
    EXPECT_LE(planner["success_at_k_ci"][0].get<double>(), rate) << name;
    EXPECT_GE(planner["success_at_k_ci"][1].get<double>(), rate) << name;
    for (const json& picks : planner["picks_per_pose"]) {
      ASSERT_EQ(picks.size(), 3u) << name;
      EXPECT_EQ(std::set<int>(picks.begin(), picks.end()).size(), 3u) << name << ": distinct";
      for (const json& c : picks) EXPECT_LT(c.get<int>(), 16 * 4) << name;
    }
    EXPECT_EQ(planner.contains("planning_s"), name != "best candidate") << name;
  }
  fs::remove_all(dir);
}

TEST(BenchmarkCli, TestObjectsMustBeUnseenAndRowsReal) {
  CommandResult r = graspd("benchmark --train can,drill --test can");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("must be unseen"), std::string::npos) << r.err;
  r = graspd("benchmark --rows sift");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("unknown row 'sift'"), std::string::npos) << r.err;
  r = graspd("benchmark --k 0");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--k"), std::string::npos) << r.err;
}

}  // namespace
