// `graspd execute` as a user's own planner uses it: a candidate the benchmark executed, named by
// its cloud index (or its coordinates) and roll, gives the outcome the benchmark recorded; a YCB
// object's resting poses are named as the benchmark names them; the sensed cloud is written for
// the planner to read; wrong requests get clear errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../common/file_text.h"
#include "graspd_command.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Candidate {
  std::string object, pose, cloud_index, x, y, z, roll, outcome;
};

// candidates.csv's rows.
std::vector<Candidate> candidates_of(const fs::path& csv) {
  std::istringstream lines(graspd::test::file_text(csv));
  std::string line;
  std::getline(lines, line);  // the header
  std::vector<Candidate> out;
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::istringstream fields(line);
    for (std::string v; std::getline(fields, v, ',');) f.push_back(v);
    out.push_back({f[0], f[1], f[3], f[4], f[5], f[6], f[10], f[11]});
  }
  return out;
}

TEST(ExecuteCli, ABenchmarkCandidateGivesTheOutcomeTheBenchmarkRecorded) {
  const fs::path dir = fs::path(testing::TempDir()) / ("execute_" + std::to_string(getpid()));
  fs::remove_all(dir);
  for (const std::string test : {"hammer", "ycb/YcbBanana"}) {
    const fs::path bench = dir / fs::path(test).filename();
    const CommandResult b =
        graspd("benchmark --test " + test +
               " --planners random --candidate-points 4 --poses 1 --out " + bench.string());
    ASSERT_EQ(b.exit_code, 0) << b.err;
    const std::vector<Candidate> candidates = candidates_of(bench / "candidates.csv");
    const json results = json::parse(graspd::test::file_text(bench / "results.json"));
    std::size_t executed_count = 0;
    for (const json& pose : results["poses"])
      executed_count += pose["candidates"].get<std::size_t>();
    ASSERT_EQ(candidates.size(), executed_count);
    // The last pose's candidates at their cloud indices, all four rolls each.
    const Candidate& last = candidates.back();
    std::string points;
    std::vector<std::string> outcomes;
    for (const Candidate& c : candidates)
      if (c.pose == last.pose) {
        if (outcomes.size() % 4 == 0) points += (points.empty() ? "" : ",") + c.cloud_index;
        outcomes.push_back(c.outcome);
      }
    const fs::path records = dir / "records.json", cloud = dir / "cloud.pcd";
    const CommandResult e = graspd(
        "execute --object " + test + " --pose " + last.pose + " --poses 1 --points " + points +
        " --angles-deg 0,45,90,135 --out " + records.string() + " --cloud-out " + cloud.string());
    ASSERT_EQ(e.exit_code, 0) << e.err;
    const json executed = json::parse(graspd::test::file_text(records));
    EXPECT_EQ(executed["pose"], last.pose);
    ASSERT_EQ(executed["records"].size(), outcomes.size());
    for (std::size_t i = 0; i < outcomes.size(); ++i)
      EXPECT_EQ(executed["records"][i]["outcome"], outcomes[i]) << test << " attempt " << i;
    EXPECT_TRUE(fs::exists(cloud));
    EXPECT_NE(graspd::test::file_text(cloud).find("normal_x"), std::string::npos);
    // Coordinates snap to the nearest sensed point: the same point, the same outcome.
    const CommandResult at = graspd(
        "execute --object " + test + " --pose " + last.pose + " --poses 1 --coordinates " + last.x +
        "," + last.y + "," + last.z + " --angles-deg " + last.roll + " --out " + records.string());
    ASSERT_EQ(at.exit_code, 0) << at.err;
    const json one = json::parse(graspd::test::file_text(records))["records"][0];
    EXPECT_EQ(std::to_string(one["cloud_index"].get<long>()), last.cloud_index);
    EXPECT_EQ(one["outcome"], last.outcome);
  }
  fs::remove_all(dir);
}

TEST(ExecuteCli, WrongRequestsGetClearErrors) {
  CommandResult r = graspd("execute --object hammer --pose sideways --points 1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no pose 'sideways' (upright, lying"), std::string::npos) << r.err;
  r = graspd("execute --object hammer --points 999999");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("not a point of the sensed cloud"), std::string::npos) << r.err;
  r = graspd("execute --object hammer --points 1 --coordinates 0,0,1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("one of them"), std::string::npos) << r.err;
  r = graspd("execute --object hammer --coordinates 0,0,1,2");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("triples"), std::string::npos) << r.err;
  r = graspd("execute --points 1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--object is required"), std::string::npos) << r.err;
  r = graspd("execute --object hammer --points 1.5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("whole number"), std::string::npos) << r.err;
}

}  // namespace
