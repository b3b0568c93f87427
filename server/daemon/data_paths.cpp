// data_paths.cpp — see data_paths.h.
#include "server/daemon/data_paths.h"

#include "server/daemon/service_error.h"

namespace graspd::server {

namespace fs = std::filesystem;

fs::path confine_to_data_dir(const fs::path& data_dir, const std::string& client_path) {
  auto refuse = [&](const std::string& why) -> ServiceError {
    return ServiceError(Refusal::path_forbidden, "path '" + client_path + "': " + why,
                        {{"path", client_path}});
  };
  if (client_path.empty()) throw refuse("empty");
  if (client_path.find('\0') != std::string::npos) throw refuse("contains a NUL byte");
  const fs::path relative(client_path);
  if (relative.is_absolute()) throw refuse("must be relative to the data directory");
  for (const fs::path& part : relative)
    if (part == "..") throw refuse("must not contain '..'");
  std::error_code ec;
  const fs::path resolved = fs::canonical(data_dir / relative, ec);
  if (ec) throw refuse("does not exist in the data directory");
  // Symlinks are resolved by canonical(): the target itself must be inside.
  const auto [end, _] =
      std::mismatch(data_dir.begin(), data_dir.end(), resolved.begin(), resolved.end());
  if (end != data_dir.end()) throw refuse("resolves outside the data directory");
  return resolved;
}

}  // namespace graspd::server
