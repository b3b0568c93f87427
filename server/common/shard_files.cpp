// shard_files.cpp — whole-or-absent writes, folder inputs and shard completeness.
#include "server/common/shard_files.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>

namespace graspd {

namespace fs = std::filesystem;

std::string read_file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path.string() + "'");
  return {std::istreambuf_iterator<char>(in), {}};
}

void write_file_atomically(const fs::path& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

void write_file_atomically(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  const fs::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot open '" + temporary.string() + "' for writing");
    write(out);
    if (!out) throw std::runtime_error("writing '" + temporary.string() + "' failed");
  }
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec)
    throw std::runtime_error("cannot rename '" + temporary.string() + "' to '" + path.string() +
                             "': " + ec.message());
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
  std::vector<std::size_t> missing;
  for (std::size_t i = 0; i < count; ++i)
    if (!by_index.count(i)) missing.push_back(i);
  if (missing.empty()) return;
  std::string list;
  for (std::size_t k = 0; k < missing.size() && k < 20; ++k)
    list += (k ? ", " : "") + std::to_string(missing[k]);
  if (missing.size() > 20) list += ", … (" + std::to_string(missing.size()) + " in all)";
  throw std::runtime_error(what + (missing.size() == 1 ? " " : "s ") + list + " of " +
                           std::to_string(count) + (missing.size() == 1 ? " is" : " are") +
                           " missing");
}

}  // namespace graspd
