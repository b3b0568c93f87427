// output_file.cpp — see output_file.h.
#include "server/daemon/output_file.h"

#include <cerrno>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "core/common/confined_dir.h"
#include "server/daemon/service_error.h"

namespace graspd::server {
namespace {

constexpr std::size_t kMaxComponentBytes = 255;  // NAME_MAX on Linux file systems
constexpr std::size_t kMaxPathBytes = 1024;

[[noreturn]] void refuse(const std::string& client_path, const std::string& why) {
  throw ServiceError(Refusal::path_forbidden, "output '" + client_path + "': " + why,
                     {{"path", client_path}});
}

// The confined folder's refusal in the server's terms, naming the client's path.
[[noreturn]] void refuse_confined(const std::string& client_path, const ConfinedFileError& e) {
  using Kind = ConfinedFileError::Kind;
  if (e.kind() == Kind::storage)
    throw ServiceError(Refusal::storage_error, "output '" + client_path + "': " + e.what(),
                       {{"path", client_path}}, e.os_error());
  if (e.kind() == Kind::other)
    throw std::runtime_error("writing output '" + client_path + "': " + e.what());
  refuse(client_path, e.what());
}

// The folder the target goes into, each component opened without following a link.
ConfinedDir target_folder(const OutputTarget& target) {
  ConfinedDir dir = ConfinedDir::open_root(target.data_dir, "the data directory");
  for (const std::string& folder : target.folders) {
    try {
      dir = dir.subdir(folder);
    } catch (const ConfinedFileError& e) {
      if (e.kind() == ConfinedFileError::Kind::missing)
        refuse(target.client_path, "folder '" + folder + "' does not exist");
      throw;
    }
  }
  return dir;
}

}  // namespace

bool is_server_file(const std::string& name) {
  return name.rfind("graspd.", 0) == 0 || name.rfind("server.json", 0) == 0 || name == "cache";
}

OutputTarget check_output_path(const std::filesystem::path& data_dir,
                               const std::string& client_path) {
  OutputTarget target{data_dir, {}, {}, client_path};
  if (client_path.empty()) refuse(client_path, "empty");
  if (client_path.find('\0') != std::string::npos) refuse(client_path, "contains a NUL byte");
  if (client_path.size() > kMaxPathBytes)
    refuse(client_path.substr(0, 64) + "…",
           "longer than " + std::to_string(kMaxPathBytes) + " bytes");
  if (client_path.front() == '/') refuse(client_path, "must be relative to the data directory");
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (start <= client_path.size()) {
    const std::size_t end = std::min(client_path.find('/', start), client_path.size());
    const std::string part = client_path.substr(start, end - start);
    if (part.empty() && end < client_path.size()) refuse(client_path, "has an empty component");
    if (part == "." || part == "..") refuse(client_path, "must not contain '.' or '..'");
    if (part.size() > kMaxComponentBytes)
      refuse(client_path, "a component is longer than 255 bytes");
    parts.push_back(part);
    start = end + 1;
  }
  if (parts.back().empty()) refuse(client_path, "names a folder, not a file");
  if (is_server_file(parts.front()))
    refuse(client_path, "the server's own files (graspd.*, server.json, cache/) cannot be written");
  target.name = parts.back();
  parts.pop_back();
  target.folders = std::move(parts);
  return target;
}

void write_output_files(const std::vector<OutputContents>& files) {
  // Folders and pending files live until every file is renamed into place; a throw before that
  // removes every temporary file.
  std::vector<std::unique_ptr<ConfinedDir>> folders;
  std::vector<std::pair<ConfinedDir::PendingFile, const OutputTarget*>> pending;
  for (const OutputContents& file : files) {
    try {
      folders.push_back(std::make_unique<ConfinedDir>(target_folder(*file.target)));
      pending.emplace_back(folders.back()->prepare_file(file.target->name, file.write),
                           file.target);
    } catch (const ConfinedFileError& e) {
      refuse_confined(file.target->client_path, e);
    }
  }
  for (auto& [file, target] : pending) {
    try {
      file.commit();
    } catch (const ConfinedFileError& e) {
      refuse_confined(target->client_path, e);
    }
  }
}

}  // namespace graspd::server
