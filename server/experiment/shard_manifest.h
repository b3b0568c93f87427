// shard_manifest.h — the manifest a shard writes beside its records file once every record of
// it is written (<records>.shard.json): which shard of how many, how many attempts it holds of
// the whole, a digest of the plan (the same for every shard of one configuration), a digest of
// the records file's bytes and the graspd version. A shard that was killed therefore has no
// manifest, and is run again (shard_records.h merges the shards).
//
// A manifest comes from another machine (shard_files.h), so reading one trusts nothing: it is
// at most 1 MiB, every number in it must be a whole number in range (attempts_total at most
// kMaxShardAttempts), and its records file must be a plain name in the manifest's own folder.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

#include "physics/sweeps/sweep_shard.h"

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

inline constexpr const char* kShardManifestSuffix = ".shard.json";

// The most attempts a sharded sweep may have (the server's own limit is 500,000 per job).
inline constexpr std::size_t kMaxShardAttempts = 100'000'000;

std::string shard_manifest_path(const std::string& records_path);  // <records>.shard.json

// Written to a temporary file and renamed into place, so a manifest is whole or absent.
// Throws std::runtime_error when it cannot be written.
void write_shard_manifest(const ShardManifest& manifest, const std::string& records_path);

// Throws std::runtime_error naming the file when it is missing or not a manifest.
ShardManifest read_shard_manifest(const std::string& manifest_path);
// The manifest in `text`; `shown` names it in errors. Throws std::runtime_error.
ShardManifest parse_shard_manifest(const std::string& text, const std::string& shown);

}  // namespace graspd
