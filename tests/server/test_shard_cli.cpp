// `graspd sweep --shard` and `graspd merge` as a lab runs them on a cluster: the shards of a
// sweep merge into the unsharded run's records byte for byte, and merge refuses, naming the
// culprit and writing nothing, shards that are missing, doubled, unfinished, changed after they
// finished, or from another configuration.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "../common/file_text.h"
#include "core/common/fnv1a.h"
#include "graspd_command.h"

namespace {

namespace fs = std::filesystem;
using graspd::test::file_text;

// Two objects so that every shard holds attempts of both; 2 × 3 points × 4 rolls = 24 attempts.
const std::string kSweep = "sweep --object can --object hammer --points 3 --angle-set 4";

class ShardCli : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) / ("shards_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // kSweep (plus `extra`), decomposing the objects once per test.
  CommandResult sweep(const std::string& extra) {
    return graspd(kSweep + " --cache-dir " + (dir_ / "hulls").string() + extra);
  }
  // Runs shard i of n of kSweep (plus `extra`) into shard-i.jsonl.
  CommandResult shard(int i, int n, const std::string& extra = "") {
    return sweep(extra + " --threads 1 --shard " + std::to_string(i) + "/" + std::to_string(n) +
                 " --out " + path("shard-" + std::to_string(i) + ".jsonl"));
  }
  std::string shards(std::initializer_list<int> indices) const {
    std::string text;
    for (const int i : indices) {
      text += ' ';
      text += path("shard-" + std::to_string(i) + ".jsonl");
    }
    return text;
  }
  fs::path dir_;
};

TEST_F(ShardCli, FourShardsMergeIntoTheUnshardedRecordsByteForByte) {
  const CommandResult whole = sweep(" --threads 2 --out " + path("whole.jsonl"));
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  for (int i = 0; i < 4; ++i) {
    const CommandResult r = shard(i, 4);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("shard " + std::to_string(i) + "/4: 6 of 24 attempts"), std::string::npos)
        << r.err;
    const nlohmann::json manifest =
        nlohmann::json::parse(file_text(path("shard-" + std::to_string(i) + ".jsonl.shard.json")));
    EXPECT_EQ(manifest["shard"], i);
    EXPECT_EQ(manifest["shards"], 4);
    EXPECT_EQ(manifest["attempts"], 6);
    EXPECT_EQ(manifest["attempts_total"], 24);
    EXPECT_EQ(manifest["configuration"]["objects"].size(), 2u);
  }
  // Given in any order, as files or as their folder.
  const CommandResult merged = graspd("merge" + shards({2, 0, 3, 1}) + " --out " + path("m.jsonl"));
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_NE(merged.err.find("merged 4 shards, 24 attempts"), std::string::npos) << merged.err;
  const std::string expected = file_text(path("whole.jsonl"));
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(file_text(path("m.jsonl")), expected);
  const fs::path merged_dir = dir_ / "merged";
  fs::create_directories(merged_dir);
  const CommandResult folder =
      graspd("merge " + dir_.string() + " --out " + (merged_dir / "all.jsonl").string());
  ASSERT_EQ(folder.exit_code, 0) << folder.err;
  EXPECT_EQ(file_text(merged_dir / "all.jsonl"), expected);
}

TEST_F(ShardCli, MergeRefusesShardsThatDoNotBelongTogetherAndWritesNothing) {
  for (int i = 0; i < 3; ++i) ASSERT_EQ(shard(i, 3).exit_code, 0);
  const std::string out = path("m.jsonl");
  const auto refused = [&](const std::string& inputs, const std::string& message) {
    const CommandResult r = graspd("merge" + inputs + " --out " + out);
    EXPECT_EQ(r.exit_code, 1) << inputs;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << inputs;
  };
  refused(shards({0, 2}), "shard 1 of 3 is missing");
  refused(shards({0, 1, 1, 2}), "shard 1/3 is given twice");

  // A shard of another seed plans other grasp points.
  fs::rename(path("shard-2.jsonl"), path("keep-2.jsonl"));
  fs::rename(path("shard-2.jsonl.shard.json"), path("keep-2.jsonl.shard.json"));
  ASSERT_EQ(shard(2, 3, " --seed 2").exit_code, 0);
  refused(shards({0, 1, 2}), "plan digests differ");

  // A shard killed before it finished has records but no manifest.
  fs::remove(path("shard-2.jsonl.shard.json"));
  refused(shards({0, 1, 2}), "has no manifest");

  // Records edited after the shard finished.
  fs::rename(path("keep-2.jsonl"), path("shard-2.jsonl"));
  fs::rename(path("keep-2.jsonl.shard.json"), path("shard-2.jsonl.shard.json"));
  std::string records = file_text(path("shard-2.jsonl"));
  const std::size_t at = records.find("\"outcome\":\"");
  ASSERT_NE(at, std::string::npos);
  records.insert(at, "\"edited\":true,");
  std::ofstream(path("shard-2.jsonl"), std::ios::trunc) << records;
  refused(shards({0, 1, 2}), "changed after shard 2/3 finished");

  // Another shard count.
  ASSERT_EQ(shard(1, 2).exit_code, 0);
  refused(shards({0, 1}), "different shard counts");
}

TEST_F(ShardCli, MergeTreatsShardFilesAsDataFromAnotherMachine) {
  for (int i = 0; i < 2; ++i) ASSERT_EQ(shard(i, 2).exit_code, 0);
  const std::string out = path("m.jsonl");
  const std::string victim = path("victim.txt");
  std::ofstream(victim) << "precious";
  // Runs the merge on both shards' manifests edited by `edit` (shard 0's is read first).
  const auto merge_edited = [&](const std::function<void(nlohmann::json&)>& edit) {
    std::string inputs;
    for (const int i : {0, 1}) {
      const std::string name = "shard-" + std::to_string(i) + ".jsonl";
      nlohmann::json manifest = nlohmann::json::parse(file_text(path(name + ".shard.json")));
      edit(manifest);
      const std::string edited = path("edited-" + std::to_string(i) + ".shard.json");
      std::ofstream(edited, std::ios::trunc) << manifest.dump();
      inputs += " " + edited;
    }
    return graspd("merge" + inputs + " --out " + out);
  };
  const auto refused = [&](const CommandResult& r, const std::string& message) {
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  };
  // Numbers that are not whole, or out of range; a claim of 3e7 attempts allocates nothing.
  refused(merge_edited([](auto& m) { m["attempts_total"] = 1e12; }), "\"attempts_total\" must be");
  refused(merge_edited([](auto& m) { m["shard"] = -1; }), "\"shard\" must be a whole number");
  refused(merge_edited([](auto& m) { m["shards"] = 2.5; }), "\"shards\" must be");
  refused(merge_edited([](auto& m) {
            m["attempts_total"] = 30'000'000;
            m["attempts"] = 15'000'000;
          }),
          "records, its manifest 15000000");
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  EXPECT_LT(usage.ru_maxrss, 800L << 10) << "KiB: a merge allocated by a manifest's claim";
  // A records file outside the manifest's folder, or not a plain file.
  refused(merge_edited([](auto& m) { m["records_file"] = "/dev/zero"; }), "plain file name");
  refused(merge_edited([](auto& m) { m["records_file"] = "../shard-0.jsonl"; }), "plain file name");
  fs::create_symlink(victim, path("link.jsonl"));
  refused(merge_edited([](auto& m) { m["records_file"] = "link.jsonl"; }), "symlink");
  ASSERT_EQ(::mkfifo(path("fifo.jsonl").c_str(), 0600), 0);
  refused(merge_edited([](auto& m) { m["records_file"] = "fifo.jsonl"; }), "not a regular file");
  // A record whose attempt is not a whole number, its digest made to match.
  std::string records = file_text(path("shard-0.jsonl"));
  const std::size_t at = records.find("\"attempt\":0,");
  ASSERT_NE(at, std::string::npos) << records.substr(0, 300);
  records.replace(at, 12, "\"attempt\":1.5,");
  std::ofstream(path("edited.jsonl"), std::ios::trunc) << records;
  refused(merge_edited([&](auto& m) {
            m["records_file"] = "edited.jsonl";
            m["records_digest"] = graspd::hex_digest(graspd::fnv1a(records));
          }),
          "holds attempt 1.5");

  // --out naming a shard's own manifest or records: refused, the shard unchanged.
  const std::string manifest = file_text(path("shard-0.jsonl.shard.json"));
  const CommandResult onto =
      graspd("merge" + shards({0, 1}) + " --out " + path("shard-0.jsonl.shard.json"));
  EXPECT_EQ(onto.exit_code, 1) << onto.err;
  EXPECT_NE(onto.err.find("is the shard manifest"), std::string::npos) << onto.err;
  EXPECT_EQ(file_text(path("shard-0.jsonl.shard.json")), manifest);
  // Links planted at the old temporary name and at the output are replaced, never followed.
  fs::create_symlink(victim, out + ".tmp");
  const CommandResult merged = graspd("merge" + shards({0, 1}) + " --out " + out);
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(file_text(victim), "precious");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out)));
  fs::remove(out);
  fs::create_symlink(victim, out);
  const CommandResult onto_link = graspd("merge" + shards({0, 1}) + " --out " + out);
  EXPECT_EQ(onto_link.exit_code, 1) << onto_link.err;
  EXPECT_NE(onto_link.err.find("symlink"), std::string::npos) << onto_link.err;
  EXPECT_EQ(file_text(victim), "precious");
}

TEST_F(ShardCli, ABadShardIsAUsageError) {
  for (const char* bad : {"4/4", "a/4", "1/0", "2"}) {
    const CommandResult r = sweep(" --shard " + std::string(bad) + " --out " + path("x.jsonl"));
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("shard '" + std::string(bad) + "'"), std::string::npos) << r.err;
  }
  const CommandResult no_out = sweep(" --shard 0/2");
  EXPECT_EQ(no_out.exit_code, 2);
  EXPECT_NE(no_out.err.find("--shard requires --out"), std::string::npos) << no_out.err;
  EXPECT_FALSE(fs::exists(path("x.jsonl")));
}

}  // namespace
