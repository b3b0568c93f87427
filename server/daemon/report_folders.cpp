// report_folders.cpp — see report_folders.h.
#include "server/daemon/report_folders.h"

#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>

#include "server/daemon/service_error.h"

namespace graspd::server {
namespace {

using Kind = ConfinedFileError::Kind;

[[noreturn]] void refuse(const ConfinedFileError& e) {
  const ServiceError::Subjects subjects{{"path", e.path()}};
  switch (e.kind()) {
    case Kind::storage:
      throw ServiceError(Refusal::storage_error, e.what(), subjects, e.os_error());
    case Kind::exists:
      throw ServiceError(Refusal::conflict, e.what(), subjects);
    case Kind::missing:
      throw ServiceError(Refusal::not_found, e.what(), subjects);
    case Kind::forbidden:
      throw ServiceError(Refusal::path_forbidden, e.what(), subjects);
    case Kind::other:
      break;
  }
  throw std::runtime_error(e.what());
}

ConfinedDir reports_folder(const std::filesystem::path& data_dir) {
  return ConfinedDir::open_root(data_dir, "DATA_DIR").make_subdir("reports");
}

// The job a published report folder names in its job.json, "" when it names none.
std::string owner_of(const ConfinedDir& reports, const std::string& name) {
  try {
    const auto doc = nlohmann::json::parse(reports.subdir(name).read_file("job.json", 1 << 16));
    return doc.value("job", "");
  } catch (const std::exception&) {
    return "";
  }
}

// Splits "reports/<name>/<a>/<b>" style relative paths into components, each checked by
// ConfinedDir itself.
std::vector<std::string> components(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream in(path);
  for (std::string part; std::getline(in, part, '/');) parts.push_back(part);
  return parts;
}

}  // namespace

bool is_report_name(const std::string& name) {
  static const std::regex pattern("[A-Za-z0-9_-][A-Za-z0-9_.-]{0,63}");
  return std::regex_match(name, pattern);
}

void check_report_name_free(const std::filesystem::path& data_dir, const std::string& name) {
  try {
    if (reports_folder(data_dir).contains(name))
      throw ServiceError(Refusal::conflict,
                         "the report folder reports/" + name +
                             " already exists; a finished report is never replaced: choose "
                             "another name",
                         {{"path", "reports/" + name}});
  } catch (const ConfinedFileError& e) {
    refuse(e);
  }
}

std::string publish_report(const std::filesystem::path& data_dir, const std::string& job,
                           const std::string& name, bool numbered,
                           const std::function<void(const ConfinedDir&)>& write,
                           const std::function<void()>& ready) {
  const std::string staging = "." + job + ".part";
  std::optional<ConfinedDir> reports;
  try {
    reports.emplace(reports_folder(data_dir));
    reports->remove_tree(staging);
    {
      const ConfinedDir folder = reports->make_subdir(staging, /*exclusive=*/true);
      folder.write_file("job.json",
                        nlohmann::json{{"job", job}, {"kind", "experiment"}}.dump(2) + "\n",
                        /*replace=*/false);
      write(folder);
    }
    ready();
    std::string chosen = name;
    for (int suffix = 2;; ++suffix) {
      if (!reports->contains(chosen)) break;
      if (owner_of(*reports, chosen) == job) {  // ours, published before a crash: never recorded
        reports->remove_tree(chosen);
        break;
      }
      if (!numbered)
        throw ConfinedFileError(
            Kind::exists, reports->shown(chosen),
            "'" + reports->shown(chosen) + "' appeared while the job ran; it is not replaced");
      chosen = name + "-" + std::to_string(suffix);
    }
    reports->rename_to(staging, *reports, chosen);
    return chosen;
  } catch (...) {
    if (reports) {
      try {
        reports->remove_tree(staging);  // frees what a full disk took, too
      } catch (const std::exception&) {
      }
    }
    try {
      throw;
    } catch (const ConfinedFileError& e) {
      refuse(e);
    }
    throw;  // not reached: the inner try rethrows everything else
  }
}

std::string read_report_file(const std::filesystem::path& data_dir, const std::string& report_dir,
                             const std::string& file) {
  try {
    std::vector<std::string> parts = components(report_dir);
    for (const std::string& part : components(file)) parts.push_back(part);
    if (parts.size() < 2 || parts.front() != "reports")
      throw ConfinedFileError(Kind::forbidden, report_dir,
                              "'" + report_dir + "' is not a report folder");
    ConfinedDir dir = ConfinedDir::open_root(data_dir, "DATA_DIR");
    for (std::size_t k = 0; k + 1 < parts.size(); ++k) dir = dir.subdir(parts[k]);
    return dir.read_file(parts.back(), kMaxReportFileBytes);
  } catch (const ConfinedFileError& e) {
    refuse(e);
  }
}

}  // namespace graspd::server
