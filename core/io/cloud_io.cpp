// cloud_io.cpp — PCD/PLY reading and PCD writing through PCL (one of the few PCL translation
// units; PCL types never leave this file).
#include "core/io/cloud_io.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace graspd {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool has_field(const pcl::PCLPointCloud2& blob, const char* name) {
  return std::any_of(blob.fields.begin(), blob.fields.end(),
                     [&](const pcl::PCLPointField& f) { return f.name == name; });
}

}  // namespace

PointCloud read_point_cloud(const std::string& path, CloudLoadReport* report) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error("cannot read point cloud '" + path + "': no such file");
  if (std::filesystem::file_size(path, ec) == 0)
    throw std::runtime_error("cannot read point cloud '" + path + "': the file is empty");

  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  const std::string ext = lower_extension(path);
  int status = -1;
  if (ext == ".pcd") {
    pcl::PCDReader reader;
    int version = 0;
    status = reader.read(path, blob, origin, orientation, version);
  } else if (ext == ".ply") {
    pcl::PLYReader reader;
    int version = 0;
    status = reader.read(path, blob, origin, orientation, version);
  } else {
    throw std::runtime_error("cannot read point cloud '" + path +
                             "': unknown extension (expected .pcd or .ply)");
  }
  if (status < 0)
    throw std::runtime_error("cannot read point cloud '" + path + "': not a valid " +
                             ext.substr(1) + " file");
  if (!has_field(blob, "x") || !has_field(blob, "y") || !has_field(blob, "z"))
    throw std::runtime_error("point cloud '" + path + "' has no x/y/z fields");

  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::fromPCLPointCloud2(blob, xyz);
  const bool with_normals =
      has_field(blob, "normal_x") && has_field(blob, "normal_y") && has_field(blob, "normal_z");
  pcl::PointCloud<pcl::Normal> normals;
  if (with_normals) pcl::fromPCLPointCloud2(blob, normals);

  PointCloud cloud;
  const std::size_t n = xyz.size();
  cloud.points.resize(3, static_cast<Eigen::Index>(n));
  if (with_normals) cloud.normals.resize(3, static_cast<Eigen::Index>(n));
  cloud.source_index.reserve(n);
  Eigen::Index kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = xyz[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    cloud.points.col(kept) << p.x, p.y, p.z;
    if (with_normals) {
      const auto& nrm = normals[i];
      cloud.normals.col(kept) << nrm.normal_x, nrm.normal_y, nrm.normal_z;
    }
    cloud.source_index.push_back(static_cast<std::uint32_t>(i));
    ++kept;
  }
  cloud.points.conservativeResize(3, kept);
  if (with_normals) cloud.normals.conservativeResize(3, kept);
  if (ext == ".pcd") cloud.sensor_origin = origin.head<3>();

  if (report) {
    report->points_in_file = n;
    report->dropped_non_finite = n - static_cast<std::size_t>(kept);
    report->file_has_normals = with_normals;
    report->invalid_normals = with_normals ? count_invalid_normals(cloud) : 0;
  }
  if (kept == 0)
    throw std::runtime_error("point cloud '" + path + "' has no finite points (" +
                             std::to_string(n) + " in the file)");
  return cloud;
}

void write_point_cloud_pcd(const std::string& path, const PointCloud& cloud) {
  if (cloud.empty()) throw std::runtime_error("refusing to write an empty cloud to '" + path + "'");
  const Eigen::Vector3f origin = cloud.sensor_origin.value_or(Eigen::Vector3f::Zero());
  int status = 0;
  pcl::PCDWriter writer;
  if (cloud.has_normals()) {
    pcl::PointCloud<pcl::PointNormal> out;
    out.resize(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const auto c = static_cast<Eigen::Index>(i);
      out[i].getVector3fMap() = cloud.points.col(c);
      out[i].getNormalVector3fMap() = cloud.normals.col(c);
      out[i].curvature = 0.0f;
    }
    out.sensor_origin_ = Eigen::Vector4f(origin.x(), origin.y(), origin.z(), 0.0f);
    status = writer.writeBinaryCompressed(path, out);
  } else {
    pcl::PointCloud<pcl::PointXYZ> out;
    out.resize(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i)
      out[i].getVector3fMap() = cloud.points.col(static_cast<Eigen::Index>(i));
    out.sensor_origin_ = Eigen::Vector4f(origin.x(), origin.y(), origin.z(), 0.0f);
    status = writer.writeBinaryCompressed(path, out);
  }
  if (status < 0) throw std::runtime_error("cannot write point cloud '" + path + "'");
}

}  // namespace graspd
