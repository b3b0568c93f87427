// report_folders.h — the folders under DATA_DIR/reports/ that experiment jobs write, and how
// the server reads files back from them (model.list, grasp.plan).
//
// Every access goes through core/common/confined_dir.h: the data directory is the trusted
// root, and from there no symlink is followed (reports/ itself included), so files planted in
// reports/ can neither redirect a write out of the data directory nor make the server read a
// file from outside it. A job writes its report into reports/.<job>.part/ and renames that to
// reports/<name>/ only when it is complete (never over an existing folder), so a report folder
// is whole or absent and belongs to one job; reports/<name>/job.json names that job.
//
// Errors are ServiceError: path_forbidden for a planted link or a file that is not regular,
// conflict for a name already taken, not_found for a missing file, storage_error (with the
// errno) when the disk is full or failing. Thread-safe.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

#include "core/common/confined_dir.h"

namespace graspd::server {

// The largest file read back from a report folder (models are a few megabytes).
inline constexpr std::size_t kMaxReportFileBytes = 256u << 20;

// Is `name` a valid report folder name (1…64 letters, digits, '.', '_', '-', not starting
// with '.')?
bool is_report_name(const std::string& name);

// Throws ServiceError(conflict) when reports/<name> exists (as anything, a symlink included).
void check_report_name_free(const std::filesystem::path& data_dir, const std::string& name);

// Writes a job's report: `write` fills reports/.<job>.part/ (created afresh, any leftover of an
// earlier try removed), which is then renamed to reports/<name>; with `numbered`, a taken name
// gets the first free "-2", "-3", … suffix instead of a refusal. Returns the name used. A folder
// named `name` whose job.json names `job` (the same job, stopped after publishing and before
// recording) is replaced. On a throw the partial folder is removed. `ready` is called just
// before the rename: it may throw to publish nothing (a cancel).
std::string publish_report(const std::filesystem::path& data_dir, const std::string& job,
                           const std::string& name, bool numbered,
                           const std::function<void(const ConfinedDir&)>& write,
                           const std::function<void()>& ready);

// The bytes of `file` ("models/4_dch.model") inside the report folder `report_dir`
// ("reports/<name>", as a job's record gives it).
std::string read_report_file(const std::filesystem::path& data_dir, const std::string& report_dir,
                             const std::string& file);

}  // namespace graspd::server
