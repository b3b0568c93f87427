// shard_records.h — the records files of a sharded sweep (sweep_shard.h) and their merge.
//
// A shard writes its records (JSON lines, in attempt order) and, only once every one of them is
// written, a manifest beside them (<records>.shard.json): which shard of how many, how many
// attempts it holds of the whole, a digest of the plan (the same for every shard of one
// configuration), a digest of the records file's bytes and the graspd version. A shard that was
// killed therefore has no manifest, and is run again.
//
// merge_shard_records checks that the shards belong together and are complete, then writes the
// records of all of them in attempt order: byte for byte the file the unsharded run writes.
// Nothing is written when a check fails; the error names the files and shards at fault.
#pragma once

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "physics/sweeps/sweep_shard.h"
#include "server/common/records_file.h"

namespace graspd {

struct ShardManifest {
  std::string command;  // "sweep" or "experiment"
  SweepShard shard;
  std::size_t attempts_total = 0;  // of the whole sweep
  std::size_t attempts = 0;        // in this shard: shard.attempts_of(attempts_total)
  std::string plan_digest;         // hex_digest(plan_digest(…)), equal for every shard
  std::string records_digest;      // hex_digest of the records file's bytes
  std::string records_file;        // the records file's name, in the manifest's folder
  std::string graspd_version;
  nlohmann::json configuration;  // what was run, for people reading it and for error messages
};

std::string shard_manifest_path(const std::string& records_path);  // <records>.shard.json

// The manifest of a finished shard of `command` whose records `writer` wrote to records_path;
// `plan_hash` is the chained sweep_digest of the run's plans.
ShardManifest shard_manifest(const std::string& command, const SweepShard& shard,
                             std::size_t attempts_total, std::uint64_t plan_hash,
                             const RecordsWriter& writer, const std::string& records_path,
                             nlohmann::json configuration);

// Written to a temporary file and renamed into place, so a manifest is whole or absent.
// Throws std::runtime_error when it cannot be written.
void write_shard_manifest(const ShardManifest& manifest, const std::string& records_path);

// Throws std::runtime_error naming the file when it is missing or not a manifest.
ShardManifest read_shard_manifest(const std::string& manifest_path);

struct MergeSummary {
  std::size_t shards = 0;
  std::size_t attempts = 0;
  std::string plan_digest;
};

// `inputs` are records files, their manifests, or folders (every *.shard.json in them).
// Throws std::runtime_error on a shard without a manifest, shards of different sweeps, graspd
// versions or shard counts, a shard given twice or missing, a records file that changed after
// its shard finished, or a record outside its shard; `out_path` is then left untouched.
MergeSummary merge_shard_records(const std::vector<std::string>& inputs,
                                 const std::string& out_path);

}  // namespace graspd
