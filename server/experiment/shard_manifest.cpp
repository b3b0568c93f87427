// shard_manifest.cpp — writing and, trusting nothing, reading shard manifests.
#include "server/experiment/shard_manifest.h"

#include <algorithm>
#include <stdexcept>

#include "server/experiment/shard_files.h"

namespace graspd {
namespace {

using nlohmann::json;

constexpr int kManifestFormat = 1;

std::runtime_error error(const std::string& what) {
  return std::runtime_error(what);
}

}  // namespace

std::string shard_manifest_path(const std::string& records_path) {
  return records_path + kShardManifestSuffix;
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

namespace {

constexpr std::size_t kMaxManifestBytes = 1 << 20;

std::string text_field(const json& doc, const char* key, const std::string& shown) {
  const json& v = doc.at(key);
  if (!v.is_string()) throw error("'" + shown + "': \"" + key + "\" must be a string");
  return v.get<std::string>();
}

// A records file's name: one plain component in the manifest's folder.
void check_records_name(const std::string& name, const std::string& shown) {
  if (name.empty() || name == "." || name == ".." || name.size() > 255 ||
      std::any_of(name.begin(), name.end(), [](char c) { return c == '/' || c == '\0'; }))
    throw error("'" + shown + "': \"records_file\" must be a plain file name in the manifest's " +
                "folder, not " + json(name).dump());
}

}  // namespace

ShardManifest parse_shard_manifest(const std::string& text, const std::string& path) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw error("'" + path + "' is not a shard manifest (" + e.what() + ")");
  }
  try {
    if (!doc.is_object()) throw error("'" + path + "' is not a shard manifest (not an object)");
    if (doc.at("graspd_shard_manifest") != kManifestFormat)
      throw error("'" + path + "' has manifest format " + doc.at("graspd_shard_manifest").dump() +
                  ", this graspd reads " + std::to_string(kManifestFormat));
    ShardManifest m;
    m.command = text_field(doc, "command", path);
    m.shard.count = whole_number(doc, "shards", kMaxShardAttempts, path);
    m.shard.index = whole_number(doc, "shard", kMaxShardAttempts, path);
    m.attempts_total = whole_number(doc, "attempts_total", kMaxShardAttempts, path);
    m.attempts = whole_number(doc, "attempts", kMaxShardAttempts, path);
    m.plan_digest = text_field(doc, "plan_digest", path);
    m.records_file = text_field(doc, "records_file", path);
    check_records_name(m.records_file, path);
    m.records_digest = text_field(doc, "records_digest", path);
    m.graspd_version = text_field(doc, "graspd_version", path);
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

ShardManifest read_shard_manifest(const std::string& path) {
  return parse_shard_manifest(read_file_bytes(path, kMaxManifestBytes), path);
}

}  // namespace graspd
