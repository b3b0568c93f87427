// shard_records.h — the records files of a sharded sweep (sweep_shard.h) and their merge.
//
// A shard writes its records (JSON lines, in attempt order) and, only once every one of them is
// written, its manifest beside them (shard_manifest.h).
//
// merge_shard_records checks that the shards belong together and are complete, then writes the
// records of all of them in attempt order: byte for byte the file the unsharded run writes.
// Nothing is written when a check fails; the error names the files and shards at fault.
//
// Shard files come from other machines (shard_files.h, shard_manifest.h): a records file is
// read from its manifest's folder without following a link, every record's attempt must be a
// whole number the shard holds, nothing is allocated by what a manifest claims, only by what
// was read, and the output is never one of the inputs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "physics/sweeps/sweep_shard.h"
#include "server/experiment/records_file.h"
#include "server/experiment/shard_manifest.h"

namespace graspd {

// The manifest of a finished shard of `command` whose records `writer` wrote to records_path;
// `plan_hash` is the chained sweep_digest of the run's plans.
ShardManifest shard_manifest(const std::string& command, const SweepShard& shard,
                             std::size_t attempts_total, std::uint64_t plan_hash,
                             const RecordsWriter& writer, const std::string& records_path,
                             nlohmann::json configuration);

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
