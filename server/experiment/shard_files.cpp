// shard_files.cpp — whole-or-absent writes, folder inputs and shard completeness.
#include "server/experiment/shard_files.h"

#include <sys/stat.h>

#include <algorithm>
#include <map>
#include <stdexcept>

#include "core/common/confined_dir.h"

namespace graspd {

namespace fs = std::filesystem;

namespace {

// The folder `path` is in, as a path open_root takes ("." for a bare file name).
fs::path folder_of(const fs::path& path) {
  return path.has_parent_path() ? path.parent_path() : fs::path(".");
}

}  // namespace

std::string read_file_bytes(const fs::path& path, std::size_t max_bytes) {
  // The user's own link is followed: resolve it, then read the file itself without a link.
  std::error_code ec;
  const fs::path target = fs::canonical(path, ec);
  if (ec) throw std::runtime_error("cannot read '" + path.string() + "': " + ec.message());
  return read_named_file(target.parent_path(), target.filename().string(), max_bytes);
}

std::string read_named_file(const fs::path& folder, const std::string& name,
                            std::size_t max_bytes) {
  try {
    return ConfinedDir::open_root(folder, folder.string()).read_file(name, max_bytes);
  } catch (const ConfinedFileError& e) {
    throw std::runtime_error(std::string("cannot read ") + e.what());
  }
}

bool same_file(const fs::path& a, const fs::path& b) {
  struct stat sa {
  }, sb{};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

void write_file_atomically(const fs::path& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

void write_file_atomically(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  const fs::path folder = folder_of(path);
  try {
    ConfinedDir::open_root(folder, folder.string()).write_file(path.filename().string(), write);
  } catch (const ConfinedFileError& e) {
    throw std::runtime_error(std::string("cannot write ") + e.what());
  }
}

std::size_t whole_number(const nlohmann::json& doc, const char* key, std::size_t max,
                         const std::string& shown) {
  const nlohmann::json& v = doc.at(key);
  if (!v.is_number_unsigned() || v.get<std::uint64_t>() > max)
    throw std::runtime_error("'" + shown + "': \"" + key + "\" must be a whole number in 0…" +
                             std::to_string(max) + ", not " + v.dump());
  return static_cast<std::size_t>(v.get<std::uint64_t>());
}

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::vector<fs::path> expand_shard_folders(const std::vector<std::string>& inputs,
                                           const std::string& suffix, const std::string& what) {
  std::vector<fs::path> out;
  for (const std::string& input : inputs) {
    if (!fs::is_directory(input)) {
      out.emplace_back(input);
      continue;
    }
    std::vector<fs::path> found;
    for (const auto& entry : fs::directory_iterator(input))
      if (entry.is_regular_file() && ends_with(entry.path().filename().string(), suffix))
        found.push_back(entry.path());
    if (found.empty()) throw std::runtime_error("no " + what + " in '" + input + "'");
    std::sort(found.begin(), found.end());
    out.insert(out.end(), found.begin(), found.end());
  }
  return out;
}

void check_every_shard_once(const std::vector<std::size_t>& indices,
                            const std::vector<fs::path>& paths, std::size_t count,
                            const std::string& what) {
  std::map<std::size_t, std::size_t> by_index;  // shard index → position in paths
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const auto [it, inserted] = by_index.emplace(indices[k], k);
    if (!inserted)
      throw std::runtime_error(what + " " + std::to_string(indices[k]) + "/" +
                               std::to_string(count) + " is given twice: '" +
                               paths[it->second].string() + "' and '" + paths[k].string() + "'");
  }
  // Every index is below count (the readers check it), so count - given are missing; only the
  // first 20 are listed (a count from a file can be huge).
  const std::size_t missing = count - by_index.size();
  if (missing == 0) return;
  std::string list;
  std::size_t listed = 0;
  for (std::size_t i = 0; i < count && listed < 20; ++i)
    if (!by_index.count(i)) list += (listed++ ? ", " : "") + std::to_string(i);
  if (missing > 20) list += ", … (" + std::to_string(missing) + " in all)";
  throw std::runtime_error(what + (missing == 1 ? " " : "s ") + list + " of " +
                           std::to_string(count) + (missing == 1 ? " is" : " are") + " missing");
}

}  // namespace graspd
