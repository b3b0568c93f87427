// shard_records.cpp — a finished shard's manifest, and the merge of shard records files.
#include "server/experiment/shard_records.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/common/fnv1a.h"
#include "server/experiment/shard_files.h"

namespace graspd {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kManifestSuffix = kShardManifestSuffix;

std::runtime_error error(const std::string& what) {
  return std::runtime_error(what);
}

// The manifests named by the inputs, in the order given (folders: sorted by name).
std::vector<fs::path> manifest_paths(const std::vector<std::string>& inputs) {
  std::vector<fs::path> out;
  for (const fs::path& path :
       expand_shard_folders(inputs, kManifestSuffix, "shard manifests (*.shard.json)")) {
    if (ends_with(path.string(), kManifestSuffix)) {
      out.push_back(path);
      continue;
    }
    const fs::path manifest = shard_manifest_path(path.string());
    if (!fs::exists(manifest))
      throw error("'" + path.string() + "' has no manifest '" + manifest.string() +
                  "': its shard did not finish (run that shard again)");
    out.push_back(manifest);
  }
  if (out.empty()) throw error("no shards given");
  return out;
}

// Every shard must describe the same sweep as the first.
void check_same_sweep(const ShardManifest& a, const fs::path& a_path, const ShardManifest& b,
                      const fs::path& b_path) {
  const auto differ = [&](const std::string& what, const std::string& va, const std::string& vb) {
    return error("'" + b_path.string() + "' and '" + a_path.string() + "' come from different " +
                 what + " (" + vb + " and " + va + "): merge the shards of one run");
  };
  if (a.command != b.command) throw differ("commands", a.command, b.command);
  if (a.graspd_version != b.graspd_version)
    throw differ("graspd versions", a.graspd_version, b.graspd_version);
  if (a.shard.count != b.shard.count)
    throw differ("shard counts", std::to_string(a.shard.count), std::to_string(b.shard.count));
  if (a.plan_digest != b.plan_digest || a.attempts_total != b.attempts_total)
    throw differ("sweeps: their plan digests differ", a.plan_digest, b.plan_digest);
}

}  // namespace

ShardManifest shard_manifest(const std::string& command, const SweepShard& shard,
                             std::size_t attempts_total, std::uint64_t plan_hash,
                             const RecordsWriter& writer, const std::string& records_path,
                             nlohmann::json configuration) {
  ShardManifest m;
  m.command = command;
  m.shard = shard;
  m.attempts_total = attempts_total;
  m.attempts = writer.written();
  m.plan_digest = hex_digest(plan_hash);
  m.records_digest = hex_digest(writer.digest());
  m.records_file = fs::path(records_path).filename().string();
  m.graspd_version = GRASPD_VERSION;
  m.configuration = std::move(configuration);
  return m;
}

namespace {

// The attempt numbers and lines of one shard's records, checked against its manifest.
std::vector<std::pair<std::size_t, std::string>> shard_lines(const ShardManifest& m,
                                                             const std::string& bytes,
                                                             const std::string& shown) {
  if (hex_digest(fnv1a(bytes)) != m.records_digest)
    throw error("'" + shown + "' changed after shard " + m.shard.text() +
                " finished (its digest is not the manifest's): run that shard again");
  std::vector<std::pair<std::size_t, std::string>> out;
  std::istringstream in(bytes);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line); ++n) {
    if (n >= m.attempts)
      throw error("'" + shown + "' has more records than its manifest's " +
                  std::to_string(m.attempts));
    json attempt;
    try {
      attempt = json::parse(line).at("attempt");
    } catch (const json::exception& e) {
      throw error("'" + shown + "' line " + std::to_string(n + 1) + " is not a grasp record (" +
                  e.what() + ")");
    }
    // Whole, in range, this shard's, and after the line before (a shard writes in order).
    const bool whole =
        attempt.is_number_unsigned() && attempt.get<std::uint64_t>() < m.attempts_total;
    const auto index = whole ? static_cast<std::size_t>(attempt.get<std::uint64_t>()) : 0;
    if (!whole || !m.shard.holds(index) || (!out.empty() && index <= out.back().first))
      throw error("'" + shown + "' line " + std::to_string(n + 1) + " holds attempt " +
                  attempt.dump() + ", which is not shard " + m.shard.text() + "'s next to hold");
    out.emplace_back(index, std::move(line));
  }
  if (n != m.attempts)
    throw error("'" + shown + "' has " + std::to_string(n) + " records, its manifest " +
                std::to_string(m.attempts));
  return out;
}

}  // namespace

MergeSummary merge_shard_records(const std::vector<std::string>& inputs,
                                 const std::string& out_path) {
  const std::vector<fs::path> paths = manifest_paths(inputs);
  std::vector<ShardManifest> manifests;
  for (const fs::path& path : paths) {
    if (same_file(path, out_path))
      throw error("the output '" + out_path + "' is the shard manifest '" + path.string() + "'");
    manifests.push_back(read_shard_manifest(path.string()));
  }

  std::vector<std::size_t> indices;
  for (std::size_t k = 0; k < manifests.size(); ++k) {
    check_same_sweep(manifests.front(), paths.front(), manifests[k], paths[k]);
    indices.push_back(manifests[k].shard.index);
  }
  const std::size_t count = manifests.front().shard.count;
  check_every_shard_once(indices, paths, count, "shard");

  // Every shard is there once and each holds its share, so the lines read are the whole sweep:
  // what is allocated follows what was read, not what a manifest claims.
  std::vector<std::pair<std::size_t, std::string>> lines;
  for (std::size_t k = 0; k < manifests.size(); ++k) {
    const ShardManifest& m = manifests[k];
    const fs::path folder = paths[k].has_parent_path() ? paths[k].parent_path() : fs::path(".");
    const fs::path records = folder / m.records_file;
    if (same_file(records, out_path))
      throw error("the output '" + out_path + "' is one of the shards' records files");
    for (auto& line : shard_lines(m, read_named_file(folder, m.records_file), records.string()))
      lines.push_back(std::move(line));
  }
  std::sort(lines.begin(), lines.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  const std::size_t total = manifests.front().attempts_total;
  if (lines.size() != total)
    throw error("the shards hold " + std::to_string(lines.size()) + " records of " +
                std::to_string(total));

  write_file_atomically(out_path, [&](std::ostream& out) {
    for (const auto& [attempt, line] : lines) out << line << '\n';
  });
  return {count, total, manifests.front().plan_digest};
}

}  // namespace graspd
