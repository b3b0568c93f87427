// `graspd experiment` as a user runs it: the paper's configuration end to end, the report
// directory's files and their agreement, the same results.json for any thread count, and
// report.html opened in headless Chromium without a console error (its screenshot is kept).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../common/file_text.h"
#include "graspd_command.h"
#include "server/experiment/headless_browser.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::size_t line_count(const fs::path& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

// The paper's configuration with two feature rows (the rest cost time, not coverage).
const std::string kArgs = "experiment --paper --rows dch,roll --bootstrap 200";

TEST(ExperimentCli, PaperReportIsCompleteConsistentAndThreadCountFree) {
  const fs::path dir = fs::path(testing::TempDir()) / ("experiment_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const CommandResult r = graspd(kArgs + " --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("4 -> 5"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("report in"), std::string::npos) << r.err;

  const json results = json::parse(graspd::test::file_text(dir / "results.json"));
  ASSERT_EQ(results["experiments"].size(), 4u);
  std::size_t attempts = 0;
  for (const auto& [set, objects] : results["data"].items())
    for (const auto& [object, counts] : objects.items())
      attempts += counts["success"].get<std::size_t>() + counts["failed"].get<std::size_t>() +
                  counts["unfeasible"].get<std::size_t>();
  for (const json& experiment : results["experiments"]) {
    for (const char* row : {"dch", "roll"}) {
      const json& d = experiment["descriptors"][row];
      const double auc = d["auc"];
      EXPECT_GE(auc, 0.0);
      EXPECT_LE(auc, 1.0);
      EXPECT_LE(d["auc_ci"][0].get<double>(), auc);
      EXPECT_GE(d["auc_ci"][1].get<double>(), auc);
      EXPECT_GT(d["n_train"].get<int>(), d["train_successes"].get<int>());
      EXPECT_GT(d["n_test"].get<int>(), 0);
      EXPECT_EQ(d["roc"].front(), json::parse("[0.0, 0.0]"));
      EXPECT_EQ(d["roc"].back(), json::parse("[1.0, 1.0]"));
      EXPECT_GT(d["params"]["c"].get<double>(), 0.0);
      EXPECT_GT(d["params"]["gamma"].get<double>(), 0.0);
    }
    EXPECT_EQ(experiment["descriptors"]["dch"]["dim"], 72);
  }
  // One CSV row per attempt, and the libsvm files in the same order.
  EXPECT_EQ(line_count(dir / "attempts.csv"), attempts + 1);
  EXPECT_EQ(line_count(dir / "features" / "dch.libsvm"), attempts);
  EXPECT_EQ(line_count(dir / "features" / "roll.libsvm"), attempts);
  const std::string report = graspd::test::file_text(dir / "report.md");
  EXPECT_NE(report.find("paper S / F / U"), std::string::npos);
  EXPECT_NE(report.find("| dch | "), std::string::npos);
  for (const char* plot : {"roc_4to4.svg", "roc_5to5.svg", "roc_4to5.svg", "roc_5to4.svg"})
    EXPECT_TRUE(fs::exists(dir / plot)) << plot;

  // Another thread count, the same bytes.
  const fs::path again = dir.string() + "_one_thread";
  const CommandResult one = graspd(kArgs + " --threads 1 --out " + again.string());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(graspd::test::file_text(again / "results.json"),
            graspd::test::file_text(dir / "results.json"));
  EXPECT_EQ(graspd::test::file_text(again / "features" / "dch.libsvm"),
            graspd::test::file_text(dir / "features" / "dch.libsvm"));

  if (graspd::find_chromium().empty()) GTEST_SKIP() << "no chromium: report.html not opened";
  for (const char* plot : {"roc_4to4.png", "roc_5to5.png", "roc_4to5.png", "roc_5to4.png"})
    EXPECT_GT(fs::file_size(dir / plot), 1000u) << plot;
  // A short virtual-time budget: the 3D view is drawn at once, not after a long wait.
  const graspd::BrowserResult page = graspd::dump_dom((dir / "report.html").string(), 1000);
  ASSERT_TRUE(page.ok) << page.error;
  EXPECT_EQ(page.dom.find("data-console-errors"), std::string::npos)
      << page.dom.substr(0, page.dom.find("<style>"));
  const std::size_t status = page.dom.find("<b id=\"status\">");
  ASSERT_NE(status, std::string::npos);
  EXPECT_EQ(page.dom.substr(status + 15, 3), "ok:") << page.dom.substr(status, 120);
  // Every attempt of the first pose: one fan of rolls per grasp point.
  EXPECT_NE(page.dom.substr(status, 120).find("rolls as fans"), std::string::npos)
      << page.dom.substr(status, 120);
  // The grasp data beside the paper's Tables 1 and 2, in the page as in report.md.
  const std::string page_text = graspd::test::file_text(dir / "report.html");
  EXPECT_NE(page_text.find("<td>64 / 74 / 93</td>"), std::string::npos);
  EXPECT_NE(page_text.find("Per angle set (Table 1)"), std::string::npos);
  // The ROC plots shade DCH's band and the best other row's.
  EXPECT_NE(graspd::test::file_text(dir / "roc_4to4.svg").find("fill-opacity"), std::string::npos);
  const std::string shot = std::string(GRASPD_TEST_OUTPUT_DIR) + "/report_screenshot.png";
  EXPECT_TRUE(graspd::screenshot((dir / "report.html").string(), shot, 1300, 1000, 1000).ok);
  fs::remove_all(dir);
  fs::remove_all(again);
}

// The data stage as cluster shards, merged, then learned from, whole and as grid shards: the
// records and the results are the unsharded run's, byte for byte; records of another
// configuration or other physics and incomplete grid shards are refused.
TEST(ExperimentCli, ShardedDataStageMergesAndLearnsAsOneRun) {
  const fs::path dir = fs::path(testing::TempDir()) / ("sharded_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string args = kArgs + " --cache-dir " + (dir / "hulls").string();
  const auto at = [&](const std::string& name) { return (dir / name).string(); };
  const CommandResult whole =
      graspd(args + " --out-records " + at("whole.jsonl") + " --out " + at("whole"));
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  for (const char* shard : {"0", "1"}) {
    const CommandResult r = graspd(args + " --threads 1 --shard " + shard + "/2 --out-records " +
                                   at(std::string("shard-") + shard + ".jsonl"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("graspd merge"), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("AUC"), std::string::npos) << "a shard does not learn: " << r.out;
  }
  const CommandResult merged = graspd("merge " + at("shard-1.jsonl") + " " + at("shard-0.jsonl") +
                                      " --out " + at("merged.jsonl"));
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(graspd::test::file_text(at("merged.jsonl")),
            graspd::test::file_text(at("whole.jsonl")));

  const CommandResult learned =
      graspd(args + " --records " + at("merged.jsonl") + " --out " + at("learned"));
  ASSERT_EQ(learned.exit_code, 0) << learned.err;
  EXPECT_EQ(learned.out, whole.out);
  const std::string results = graspd::test::file_text(dir / "whole" / "results.json");
  ASSERT_FALSE(results.empty());
  EXPECT_EQ(graspd::test::file_text(dir / "learned" / "results.json"), results);

  // The learning stage's trainings as two grid shards, combined: the same results again.
  fs::create_directories(dir / "grid");
  for (const char* shard : {"0", "1"}) {
    const CommandResult r =
        graspd(args + " --threads 1 --records " + at("merged.jsonl") + " --grid-shard " + shard +
               "/2 --out-grid " + at(std::string("grid/") + shard + ".grid.json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("--grid-results"), std::string::npos) << r.err;
  }
  const CommandResult combined =
      graspd(args + " --records " + at("merged.jsonl") + " --grid-results " + at("grid") +
             " --out " + at("grid_learned"));
  ASSERT_EQ(combined.exit_code, 0) << combined.err;
  EXPECT_EQ(graspd::test::file_text(dir / "grid_learned" / "results.json"), results);
  const CommandResult gap = graspd(args + " --records " + at("merged.jsonl") + " --grid-results " +
                                   at("grid/1.grid.json"));
  EXPECT_EQ(gap.exit_code, 1);
  EXPECT_NE(gap.err.find("grid shard 0 of 2 is missing"), std::string::npos) << gap.err;
  const CommandResult other_folds =
      graspd(args + " --folds 5 --records " + at("merged.jsonl") + " --grid-results " + at("grid"));
  EXPECT_EQ(other_folds.exit_code, 1);
  EXPECT_NE(other_folds.err.find("other records or learning options"), std::string::npos)
      << other_folds.err;

  const CommandResult other = graspd(args + " --seed 2 --records " + at("merged.jsonl"));
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_NE(other.err.find("line 1: the point is"), std::string::npos) << other.err;
  EXPECT_NE(other.err.find("another configuration"), std::string::npos) << other.err;
  // Records of other physics (such as an earlier release's defaults): every parameter that
  // differs is named at once, with the flags that plan as the records were run.
  const CommandResult other_physics =
      graspd(args + " --finger-rotation-locked false --solver-iterations 50 --records " +
             at("merged.jsonl"));
  EXPECT_EQ(other_physics.exit_code, 1);
  EXPECT_NE(other_physics.err.find("line 1: physics finger_rotation_locked is true (the plan's "
                                   "false), solver_iterations is 20 (the plan's 50)"),
            std::string::npos)
      << other_physics.err;
  EXPECT_NE(other_physics.err.find("plan as they were run: --finger-rotation-locked true "
                                   "--solver-iterations 20"),
            std::string::npos)
      << other_physics.err;
  // A record from before a parameter existed: named as missing, and no overrides offered
  // (none restates the physics of a graspd without it).
  {
    std::ifstream in(at("merged.jsonl"));
    std::ofstream out(at("older.jsonl"));
    std::string line;
    for (bool first = true; std::getline(in, line); first = false) {
      json record = json::parse(line);
      if (first) record["physics"].erase("finger_rotation_locked");
      out << record.dump() << '\n';
    }
  }
  const CommandResult older = graspd(args + " --records " + at("older.jsonl"));
  EXPECT_EQ(older.exit_code, 1);
  EXPECT_NE(older.err.find("line 1: physics finger_rotation_locked is missing (the plan's true): "
                           "records of a graspd from before a parameter"),
            std::string::npos)
      << older.err;
  EXPECT_EQ(older.err.find("plan as they were run"), std::string::npos) << older.err;
  const CommandResult both = graspd(args + " --shard 0/2 --records " + at("merged.jsonl"));
  EXPECT_EQ(both.exit_code, 2);
  fs::remove_all(dir);
}

TEST(ExperimentCli, TrainsOnChosenObjectsAndTestsOnAnUnseenOne) {
  const fs::path dir =
      fs::path(testing::TempDir()) / ("experiment_ycb_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const CommandResult r = graspd(
      "experiment --train ycb/YcbFoamBrick,ycb/YcbGelatinBox --test ycb/YcbPottedMeatCan "
      "--rest-poses 2 --rows dch,roll --folds 3 --bootstrap 50 --out " +
      dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Each object's resting poses are reported as they are found.
  EXPECT_NE(r.err.find("YcbGelatinBox: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("distinct poses; swept: rest1"), std::string::npos) << r.err;
  const json results = json::parse(graspd::test::file_text(dir / "results.json"));
  EXPECT_EQ(results["configuration"]["train_objects"],
            json::parse(R"(["YcbFoamBrick","YcbGelatinBox"])"));
  EXPECT_EQ(results["configuration"]["test_objects"], json::parse(R"(["YcbPottedMeatCan"])"));
  for (const auto& [set, objects] : results["data"].items()) {
    EXPECT_EQ(objects.size(), 3u) << set;
    EXPECT_TRUE(objects.contains("YcbPottedMeatCan")) << objects.dump();
  }
  for (const json& experiment : results["experiments"]) {
    const json& dch = experiment["descriptors"]["dch"];
    EXPECT_GT(dch["n_test"].get<int>(), 0);
    EXPECT_GE(dch["auc"].get<double>(), 0.0);
  }
  // The attempts name objects by folder and poses by rest.
  const std::string attempts = graspd::test::file_text(dir / "attempts.csv");
  EXPECT_NE(attempts.find("YcbFoamBrick,rest1"), std::string::npos) << attempts.substr(0, 300);
  EXPECT_EQ(attempts.find("model.urdf"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ExperimentCli, LeaveOneOutHoldsOutEachObjectAndPoolsTheFolds) {
  const fs::path dir =
      fs::path(testing::TempDir()) / ("experiment_loo_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const CommandResult r = graspd(
      "experiment --leave-one-out ycb/YcbFoamBrick,ycb/YcbGelatinBox,ycb/YcbPottedMeatCan "
      "--rest-poses 2 --rows dch,roll --folds 3 --bootstrap 50 --out " +
      dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| **pooled** |"), std::string::npos) << r.out;
  const json results = json::parse(graspd::test::file_text(dir / "results.json"));
  const json& loo = results["leave_one_out"];
  ASSERT_EQ(loo["objects"].size(), 3u) << loo.dump();
  for (const char* experiment : {"4→4", "5→5", "4→5", "5→4"})
    for (const char* row : {"dch", "roll"}) {
      // The pool is every fold's test attempts: the held-out objects' counts add up.
      std::size_t n = 0, successes = 0;
      for (const auto& [object, folds] : loo["objects"].items()) {
        ASSERT_TRUE(folds.contains(experiment)) << object << ": " << folds.dump();
        n += folds[experiment][row]["n_test"].get<std::size_t>();
        successes += folds[experiment][row]["test_successes"].get<std::size_t>();
      }
      const json& pooled = loo["pooled"][experiment][row];
      EXPECT_EQ(pooled["n_test"].get<std::size_t>(), n) << experiment << " " << row;
      EXPECT_EQ(pooled["test_successes"].get<std::size_t>(), successes);
      EXPECT_LE(pooled["auc_ci"][0].get<double>(), pooled["auc"].get<double>());
      EXPECT_GE(pooled["auc_ci"][1].get<double>(), pooled["auc"].get<double>());
    }
  // The experiments of results.json are the pooled ones.
  EXPECT_EQ(results["experiments"][0]["descriptors"]["dch"]["n_test"],
            loo["pooled"]["4→4"]["dch"]["n_test"]);
  EXPECT_TRUE(fs::exists(dir / "report.md"));
  EXPECT_TRUE(fs::exists(dir / "roc_4to5.svg"));
  // The page: the pooled results as an experiment's page shows them, then each fold's AUC, the
  // same cells as report.md's.
  const std::string page = graspd::test::file_text(dir / "report.html");
  EXPECT_NE(page.find("<h1>graspd experiment: leave one out</h1>"), std::string::npos);
  EXPECT_NE(page.find("<h2>Each object held out</h2>"), std::string::npos);
  EXPECT_EQ(page.find("Trained on"), std::string::npos);  // no fold's training set is the run's
  char pooled_cell[64];
  const json& dch = loo["pooled"]["4→4"]["dch"];
  std::snprintf(pooled_cell, sizeof pooled_cell, "%.3f %.3f–%.3f (%zu)", dch["auc"].get<double>(),
                dch["auc_ci"][0].get<double>(), dch["auc_ci"][1].get<double>(),
                dch["n_test"].get<std::size_t>());
  EXPECT_NE(page.find(std::string("<td>pooled</td><td>") + pooled_cell), std::string::npos)
      << pooled_cell;
  const std::string cell(pooled_cell);
  const std::string bold_auc = "**" + cell.substr(0, cell.find(' ')) + "**" +
                               cell.substr(cell.find(' '));  // report.md bolds the AUC
  EXPECT_NE(graspd::test::file_text(dir / "report.md").find(bold_auc), std::string::npos)
      << bold_auc;
  fs::remove_all(dir);
}

TEST(ExperimentCli, ATestObjectMustBeUnseenAndTrainGoesWithTest) {
  CommandResult r = graspd("experiment --train can,ycb/YcbPear --test ycb/YcbPear");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("test objects must be unseen"), std::string::npos) << r.err;
  r = graspd("experiment --train can,drill");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("'train' and 'test' go together"), std::string::npos) << r.err;
  r = graspd("experiment --leave-one-out ycb --train can --test hammer");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("replaces 'train' and 'test'"), std::string::npos) << r.err;
  r = graspd("experiment --leave-one-out ycb/YcbPear");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("at least two objects"), std::string::npos) << r.err;
  r = graspd("experiment --train can --test no/such/object");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no/such/object"), std::string::npos) << r.err;
}

TEST(ExperimentCli, BadOptionsAreRefusedClearly) {
  CommandResult r = graspd("experiment --rows dch,sift");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("unknown row 'sift'"), std::string::npos) << r.err;
  r = graspd("experiment --folds 1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--folds"), std::string::npos) << r.err;
  r = graspd("experiment --paper --scaled");
  EXPECT_NE(r.exit_code, 0);
}

}  // namespace
