// shard_records.cpp — shard manifests and the merge of shard records files.
#include "server/common/shard_records.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/common/fnv1a.h"
#include "server/common/shard_files.h"

namespace graspd {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kManifestSuffix = ".shard.json";
constexpr int kManifestFormat = 1;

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

std::string shard_manifest_path(const std::string& records_path) {
  return records_path + kManifestSuffix;
}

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

void write_shard_manifest(const ShardManifest& m, const std::string& records_path) {
  const json doc = {{"graspd_shard_manifest", kManifestFormat},
                    {"command", m.command},
                    {"shard", m.shard.index},
                    {"shards", m.shard.count},
                    {"attempts_total", m.attempts_total},
                    {"attempts", m.attempts},
                    {"plan_digest", m.plan_digest},
                    {"records_file", m.records_file},
                    {"records_digest", m.records_digest},
                    {"graspd_version", m.graspd_version},
                    {"configuration", m.configuration}};
  write_file_atomically(shard_manifest_path(records_path), doc.dump(2) + '\n');
}

ShardManifest read_shard_manifest(const std::string& path) {
  json doc;
  try {
    doc = json::parse(read_file_bytes(path));
  } catch (const json::exception& e) {
    throw error("'" + path + "' is not a shard manifest (" + e.what() + ")");
  }
  try {
    if (doc.at("graspd_shard_manifest").get<int>() != kManifestFormat)
      throw error("'" + path + "' has manifest format " + doc.at("graspd_shard_manifest").dump() +
                  ", this graspd reads " + std::to_string(kManifestFormat));
    ShardManifest m;
    m.command = doc.at("command").get<std::string>();
    m.shard.index = doc.at("shard").get<std::size_t>();
    m.shard.count = doc.at("shards").get<std::size_t>();
    m.attempts_total = doc.at("attempts_total").get<std::size_t>();
    m.attempts = doc.at("attempts").get<std::size_t>();
    m.plan_digest = doc.at("plan_digest").get<std::string>();
    m.records_file = doc.at("records_file").get<std::string>();
    m.records_digest = doc.at("records_digest").get<std::string>();
    m.graspd_version = doc.at("graspd_version").get<std::string>();
    m.configuration = doc.value("configuration", json::object());
    if (m.shard.count == 0 || m.shard.index >= m.shard.count ||
        m.attempts != m.shard.attempts_of(m.attempts_total))
      throw error("'" + path + "' is inconsistent: shard " + m.shard.text() + " of " +
                  std::to_string(m.attempts_total) + " attempts cannot hold " +
                  std::to_string(m.attempts));
    return m;
  } catch (const json::exception& e) {
    throw error("'" + path + "' is not a shard manifest (" + e.what() + ")");
  }
}

MergeSummary merge_shard_records(const std::vector<std::string>& inputs,
                                 const std::string& out_path) {
  const std::vector<fs::path> paths = manifest_paths(inputs);
  std::vector<ShardManifest> manifests;
  for (const fs::path& path : paths) manifests.push_back(read_shard_manifest(path.string()));

  std::vector<std::size_t> indices;
  for (std::size_t k = 0; k < manifests.size(); ++k) {
    check_same_sweep(manifests.front(), paths.front(), manifests[k], paths[k]);
    indices.push_back(manifests[k].shard.index);
  }
  const std::size_t count = manifests.front().shard.count;
  check_every_shard_once(indices, paths, count, "shard");

  const std::size_t total = manifests.front().attempts_total;
  std::vector<std::optional<std::string>> lines(total);
  for (std::size_t k = 0; k < manifests.size(); ++k) {
    const ShardManifest& m = manifests[k];
    const fs::path records = paths[k].parent_path() / m.records_file;
    if (fs::weakly_canonical(records) == fs::weakly_canonical(out_path))
      throw error("the output '" + out_path + "' is one of the shards' records files");
    const std::string bytes = read_file_bytes(records);
    if (hex_digest(fnv1a(bytes)) != m.records_digest)
      throw error("'" + records.string() + "' changed after shard " + m.shard.text() +
                  " finished (its digest is not the manifest's): run that shard again");
    std::istringstream in(bytes);
    std::size_t n = 0;
    for (std::string line; std::getline(in, line); ++n) {
      std::size_t attempt = 0;
      try {
        attempt = json::parse(line).at("attempt").get<std::size_t>();
      } catch (const json::exception& e) {
        throw error("'" + records.string() + "' line " + std::to_string(n + 1) +
                    " is not a grasp record (" + e.what() + ")");
      }
      if (attempt >= total || !m.shard.holds(attempt) || lines[attempt])
        throw error("'" + records.string() + "' line " + std::to_string(n + 1) + " holds attempt " +
                    std::to_string(attempt) + ", which is not shard " + m.shard.text() +
                    "'s to hold");
      lines[attempt] = std::move(line);
    }
    if (n != m.attempts)
      throw error("'" + records.string() + "' has " + std::to_string(n) +
                  " records, its manifest " + std::to_string(m.attempts));
  }

  write_file_atomically(out_path, [&](std::ostream& out) {
    for (const std::optional<std::string>& line : lines) out << *line << '\n';
  });
  return {count, total, manifests.front().plan_digest};
}

}  // namespace graspd
