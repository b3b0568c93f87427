// grid_shards.cpp — grid shard files: their JSON, their digest, and the check that they belong
// together.
#include "server/experiment/grid_shards.h"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/common/fnv1a.h"
#include "server/experiment/attempt_features.h"
#include "server/experiment/shard_files.h"

namespace graspd {
namespace {

// Bounds on what a grid shard file may claim (the extended grid is 100 cells × 10 folds).
constexpr std::size_t kMaxGridShards = 1'000'000;
constexpr std::size_t kMaxGridTasks = 100'000'000;

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kGridShardFormat = 1;

std::runtime_error not_a_grid_shard(const std::string& path, const std::string& why) {
  return std::runtime_error("'" + path + "' is not a grid shard file (" + why + ")");
}

}  // namespace

std::string learning_digest(const std::string& records_bytes, const ExperimentOptions& options) {
  const SvmParams& svm = options.search.base;
  const json key = {{"records", hex_digest(fnv1a(records_bytes))},
                    {"rows", options.rows.empty() ? feature_row_names() : options.rows},
                    {"c_values", options.search.grid.c_values},
                    {"gamma_values", options.search.grid.gamma_values},
                    {"folds", options.search.folds},
                    {"seed", options.seed},
                    {"balance_classes", svm.balance_classes},
                    {"tolerance", svm.tolerance},
                    {"cache_mb", svm.cache_mb},
                    {"train_objects", options.train_objects},
                    {"test_objects", options.test_objects}};
  return hex_digest(fnv1a(key.dump()));
}

void write_grid_shard(const std::string& path, const GridShardFile& file) {
  json searches = json::array();
  for (const SearchScores& s : file.searches) {
    json auc = json::array();
    for (const std::optional<double>& value : s.auc) auc.push_back(value ? json(*value) : json());
    searches.push_back({{"train_angles", to_string(s.train_angles)},
                        {"row", s.row},
                        {"cells", s.size.cells},
                        {"folds", s.size.folds},
                        {"requested_folds", s.size.requested_folds},
                        {"tasks", s.tasks},
                        {"auc", auc}});
  }
  const json doc = {{"graspd_grid_shard", kGridShardFormat},
                    {"shard", file.shard.index},
                    {"shards", file.shard.count},
                    {"learning_digest", file.learning_digest},
                    {"graspd_version", GRASPD_VERSION},
                    {"searches", searches}};
  write_file_atomically(path, doc.dump() + '\n');
}

GridShardFile read_grid_shard(const std::string& path) {
  json doc;
  try {
    doc = json::parse(read_file_bytes(path));
  } catch (const json::exception& e) {
    throw not_a_grid_shard(path, e.what());
  }
  try {
    if (!doc.is_object() || !doc.contains("graspd_grid_shard"))
      throw not_a_grid_shard(path, "no graspd_grid_shard field");
    if (doc.at("graspd_grid_shard").get<int>() != kGridShardFormat)
      throw std::runtime_error("'" + path + "' has grid shard format " +
                               doc.at("graspd_grid_shard").dump() + ", this graspd reads " +
                               std::to_string(kGridShardFormat));
    GridShardFile file;
    file.shard.count = whole_number(doc, "shards", kMaxGridShards, path);
    file.shard.index = whole_number(doc, "shard", kMaxGridShards, path);
    if (file.shard.count == 0 || file.shard.index >= file.shard.count)
      throw not_a_grid_shard(path, "shard " + file.shard.text() + " does not exist");
    file.learning_digest = doc.at("learning_digest").get<std::string>();
    file.graspd_version = doc.at("graspd_version").get<std::string>();
    for (const json& s : doc.at("searches")) {
      SearchScores scores;
      const std::optional<AngleSet> angles =
          parse_angle_set(s.at("train_angles").get<std::string>());
      if (!angles) throw not_a_grid_shard(path, "its searches name an unknown angle set");
      scores.train_angles = *angles;
      scores.row = s.at("row").get<std::string>();
      scores.size.cells = whole_number(s, "cells", kMaxGridTasks, path);
      scores.size.folds = static_cast<int>(whole_number(s, "folds", 1000, path));
      scores.size.requested_folds =
          static_cast<int>(whole_number(s, "requested_folds", 1000, path));
      if (!s.at("tasks").is_array() || !s.at("auc").is_array())
        throw not_a_grid_shard(path, "a search's tasks and auc must be lists");
      for (const json& task : s.at("tasks")) {
        if (!task.is_number_unsigned() || task.get<std::uint64_t>() >= kMaxGridTasks)
          throw not_a_grid_shard(path,
                                 "a training number must be a whole number, not " + task.dump());
        scores.tasks.push_back(static_cast<std::size_t>(task.get<std::uint64_t>()));
      }
      for (const json& value : s.at("auc")) {
        if (!value.is_null() &&
            !(value.is_number() && value.get<double>() >= 0.0 && value.get<double>() <= 1.0))
          throw not_a_grid_shard(path,
                                 "an AUC must be a number in 0…1 or null, not " + value.dump());
        scores.auc.push_back(value.is_null() ? std::nullopt
                                             : std::optional<double>(value.get<double>()));
      }
      if (scores.auc.size() != scores.tasks.size())
        throw not_a_grid_shard(path, "a search has " + std::to_string(scores.tasks.size()) +
                                         " trainings and " + std::to_string(scores.auc.size()) +
                                         " scores");
      file.searches.push_back(std::move(scores));
    }
    return file;
  } catch (const json::exception& e) {
    throw not_a_grid_shard(path, e.what());
  }
}

std::vector<SearchScores> read_grid_shards(const std::vector<std::string>& inputs,
                                           const std::string& expected_digest) {
  const std::vector<fs::path> paths =
      expand_shard_folders(inputs, kGridShardSuffix, "grid shard files (*.grid.json)");
  if (paths.empty()) throw std::runtime_error("no grid shard files given");
  std::vector<GridShardFile> files;
  std::vector<std::size_t> indices;
  for (const fs::path& path : paths) {
    files.push_back(read_grid_shard(path.string()));
    const GridShardFile& f = files.back();
    if (f.graspd_version != GRASPD_VERSION)
      throw std::runtime_error("'" + path.string() + "' was written by graspd " + f.graspd_version +
                               ", this is " + GRASPD_VERSION);
    if (f.learning_digest != expected_digest)
      throw std::runtime_error("'" + path.string() +
                               "' holds scores for other records or learning options (digest " +
                               f.learning_digest + ", this run's " + expected_digest +
                               "): give the grid shards of these records and options");
    if (f.shard.count != files.front().shard.count)
      throw std::runtime_error("'" + path.string() + "' and '" + paths.front().string() +
                               "' come from different grid shard counts (" +
                               std::to_string(f.shard.count) + " and " +
                               std::to_string(files.front().shard.count) + ")");
    indices.push_back(f.shard.index);
  }
  check_every_shard_once(indices, paths, files.front().shard.count, "grid shard");
  std::vector<SearchScores> scores;
  for (GridShardFile& f : files)
    for (SearchScores& s : f.searches) scores.push_back(std::move(s));
  return scores;
}

}  // namespace graspd
