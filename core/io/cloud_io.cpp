// cloud_io.cpp — reading and writing clouds: file access, format dispatch by extension, and
// the shared clean-up (dropping non-finite points, recording original indices).
#include "core/io/cloud_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "core/io/cloud_formats.h"

namespace graspd {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// The file's bytes. Read, not mapped: a file truncated while mapped would raise SIGBUS in the
// server. Into a buffer left uninitialised (a std::string would first zero a frame's megabytes).
struct FileBytes {
  std::unique_ptr<char[]> data;
  std::size_t size = 0;
  [[nodiscard]] std::string_view view() const { return {data.get(), size}; }
};

FileBytes read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read point cloud '" + path + "': cannot open it");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw std::runtime_error("cannot read point cloud '" + path + "': read error");
  FileBytes bytes;
  bytes.size = static_cast<std::size_t>(size);
  bytes.data.reset(new char[bytes.size]);
  in.seekg(0);
  in.read(bytes.data.get(), static_cast<std::streamsize>(bytes.size));
  if (!in) throw std::runtime_error("cannot read point cloud '" + path + "': read error");
  return bytes;
}

}  // namespace

PointCloud read_point_cloud(const std::string& path, CloudLoadReport* report,
                            std::size_t max_points) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error("cannot read point cloud '" + path + "': no such file");
  const std::string ext = lower_extension(path);
  if (ext != ".pcd" && ext != ".ply")
    throw std::runtime_error("cannot read point cloud '" + path +
                             "': unknown extension (expected .pcd or .ply)");
  const FileBytes file = read_file(path);
  const std::string_view bytes = file.view();
  if (bytes.empty())
    throw std::runtime_error("cannot read point cloud '" + path + "': the file is empty");

  cloud_formats::DecodedColumns columns;
  try {
    columns = ext == ".pcd" ? cloud_formats::decode_pcd(bytes, max_points)
                            : cloud_formats::decode_ply(bytes, max_points);
  } catch (const PointLimitExceeded& e) {
    throw PointLimitExceeded("cannot read point cloud '" + path + "': " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("cannot read point cloud '" + path + "': " + e.what());
  }

  const std::size_t n = columns.points;
  const bool with_normals = columns.normals.size() > 0;
  PointCloud cloud;
  cloud.points = std::move(columns.positions);
  cloud.normals = std::move(columns.normals);
  cloud.source_index.reserve(n);
  // Non-finite points are dropped by moving the kept ones down in place.
  Eigen::Index kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto column = static_cast<Eigen::Index>(i);
    if (!cloud.points.col(column).allFinite()) continue;
    if (kept != column) {
      cloud.points.col(kept) = cloud.points.col(column);
      if (with_normals) cloud.normals.col(kept) = cloud.normals.col(column);
    }
    cloud.source_index.push_back(static_cast<std::uint32_t>(i));
    ++kept;
  }
  cloud.points.conservativeResize(3, kept);
  if (with_normals) cloud.normals.conservativeResize(3, kept);
  cloud.sensor_origin = columns.sensor_origin;

  if (report) {
    report->points_in_file = n;
    // The organisation is kept only when it describes the file's points.
    const bool organised = columns.height > 1 && columns.width * columns.height == n;
    report->layout.width = organised ? columns.width : n;
    report->layout.height = organised ? columns.height : 1;
    report->layout.other_fields = std::move(columns.other_fields);
    report->layout.other_values = std::move(columns.other_values);
    report->dropped_non_finite = n - static_cast<std::size_t>(kept);
    report->file_has_normals = with_normals;
    report->missing_normals = with_normals ? count_missing_normals(cloud) : 0;
    report->invalid_normals = with_normals ? count_invalid_normals(cloud) : 0;
  }
  if (kept == 0)
    throw std::runtime_error("point cloud '" + path + "' has no finite points (" +
                             std::to_string(n) + " in the file)");
  return cloud;
}

void write_point_cloud_pcd(const std::string& path, const PointCloud& cloud,
                           const CloudFileLayout& layout) {
  if (cloud.empty()) throw std::runtime_error("refusing to write an empty cloud to '" + path + "'");
  const std::size_t record = cloud_formats::other_record_bytes(layout.other_fields);
  const std::size_t file_points =
      layout.other_fields.empty() ? 0
                                  : layout.other_values.size() / std::max<std::size_t>(record, 1);
  const bool organised = layout.height > 1;
  const std::size_t slots = organised ? layout.width * layout.height : cloud.size();
  // Where point i goes, and which file point's other values it carries.
  const auto fail_fit = [&](std::size_t index, const std::string& what) {
    throw std::runtime_error("cannot write '" + path + "' as " + what + ": point index " +
                             std::to_string(index) + " does not fit");
  };
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::size_t source = cloud.original_index(i);
    if (organised && source >= slots)
      fail_fit(source, "an organised " + std::to_string(layout.width) + "×" +
                           std::to_string(layout.height) + " cloud");
    if (!layout.other_fields.empty() && source >= file_points)
      fail_fit(source, "a cloud with the file's other fields");
  }
  const Eigen::Matrix3Xf no_normals;
  const Eigen::Matrix3Xf* points = &cloud.points;
  const Eigen::Matrix3Xf* normals = cloud.has_normals() ? &cloud.normals : &no_normals;
  Eigen::Matrix3Xf grid_points, grid_normals;
  std::string other;
  if (organised) {
    const auto n = static_cast<Eigen::Index>(slots);
    grid_points.setConstant(3, n, std::numeric_limits<float>::quiet_NaN());
    if (cloud.has_normals())
      grid_normals.setConstant(3, n, std::numeric_limits<float>::quiet_NaN());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const auto slot = static_cast<Eigen::Index>(cloud.original_index(i));
      grid_points.col(slot) = cloud.points.col(static_cast<Eigen::Index>(i));
      if (cloud.has_normals())
        grid_normals.col(slot) = cloud.normals.col(static_cast<Eigen::Index>(i));
    }
    points = &grid_points;
    normals = cloud.has_normals() ? &grid_normals : &no_normals;
    // Every slot keeps its own values (an empty pixel's colour too): the file's, in order.
    if (!layout.other_fields.empty()) other.assign(layout.other_values, 0, slots * record);
    if (other.size() < slots * record) other.resize(slots * record, '\0');
  } else if (!layout.other_fields.empty()) {
    other.resize(cloud.size() * record);
    for (std::size_t i = 0; i < cloud.size(); ++i)
      std::memcpy(other.data() + i * record,
                  layout.other_values.data() + cloud.original_index(i) * record, record);
  }
  const std::string bytes = cloud_formats::encode_pcd(
      *points, *normals, cloud.sensor_origin.value_or(Eigen::Vector3f::Zero()),
      organised ? layout.width : cloud.size(), organised ? layout.height : 1, layout.other_fields,
      other);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw std::runtime_error("cannot write point cloud '" + path + "'");
}

bool remove_field(CloudFileLayout& layout, const std::string& name) {
  const auto it = std::find_if(layout.other_fields.begin(), layout.other_fields.end(),
                               [&](const CloudField& f) { return f.name == name; });
  if (it == layout.other_fields.end()) return false;
  const std::size_t record = cloud_formats::other_record_bytes(layout.other_fields);
  std::size_t offset = 0;
  for (auto f = layout.other_fields.begin(); f != it; ++f) offset += f->bytes();
  const std::size_t width = it->bytes();
  const std::size_t points = record == 0 ? 0 : layout.other_values.size() / record;
  std::string kept;
  kept.reserve(points * (record - width));
  for (std::size_t i = 0; i < points; ++i) {
    const char* r = layout.other_values.data() + i * record;
    kept.append(r, offset);
    kept.append(r + offset + width, record - offset - width);
  }
  layout.other_fields.erase(it);
  layout.other_values = std::move(kept);
  return true;
}

}  // namespace graspd
