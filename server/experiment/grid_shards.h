// grid_shards.h — the files of a sharded learning stage (search_shard.h): one per grid shard with
// the scores of the trainings it holds, and reading all of them back for the run that combines
// them into the experiment's results.
//
// A grid shard file (JSON, written whole or not at all; folders are searched for *.grid.json)
// holds which shard of how many, the graspd version, a digest of everything that decides the
// scores (the records file's bytes and the learning options), and for every search its size and
// the scores of the shard's trainings. Scores are written as the shortest decimal that reads
// back as the same double, so the combined results are the unsharded run's bit for bit.
#pragma once

#include <string>
#include <vector>

#include "physics/sweeps/sweep_shard.h"
#include "server/experiment/search_shard.h"

namespace graspd {

inline constexpr const char* kGridShardSuffix = ".grid.json";

struct GridShardFile {
  SweepShard shard;
  std::string learning_digest;  // learning_digest(…) of the run that wrote it
  std::string graspd_version;   // read back; write_grid_shard writes this graspd's
  std::vector<SearchScores> searches;
};

// A digest of what decides the trainings' scores: the records (their file's bytes) and the
// learning options (rows, grid, folds, seed, SVM settings, training and test objects).
std::string learning_digest(const std::string& records_bytes, const ExperimentOptions& options);

// Throws std::runtime_error naming the file when it cannot be written.
void write_grid_shard(const std::string& path, const GridShardFile& file);
// Throws std::runtime_error naming the file when it is missing or not a grid shard file.
GridShardFile read_grid_shard(const std::string& path);

// Every score of the grid shards `inputs` (files, or folders of *.grid.json). Throws
// std::runtime_error, naming the files, when one is not a grid shard file, was computed for
// other records or options than `expected_digest` says, comes from another graspd version or
// shard count, or when a shard is given twice or missing.
std::vector<SearchScores> read_grid_shards(const std::vector<std::string>& inputs,
                                           const std::string& expected_digest);

}  // namespace graspd
