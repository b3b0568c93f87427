// Cloud reading: the repository's real Kinect clouds, and our PCD/PLY decoders checked against
// PCL's own reader on files PCL wrote in every encoding (this test links pcl_io; graspd does not).
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/io/cloud_io.h"

namespace graspd {
namespace {

TEST(CloudIo, ReadsTheKinectSceneAndDropsNaNPoints) {
  CloudLoadReport report;
  const PointCloud cloud =
      read_point_cloud(GRASPD_DATA_DIR "/clouds/milk_cartoon_all_small_clorox.pcd", &report);
  EXPECT_EQ(report.points_in_file, 307200u);  // 640 × 480, as SOURCES.md says
  EXPECT_EQ(cloud.size(), 241407u);
  EXPECT_EQ(report.dropped_non_finite, 307200u - 241407u);
  EXPECT_FALSE(report.file_has_normals);
  ASSERT_TRUE(cloud.sensor_origin.has_value());
  EXPECT_EQ(*cloud.sensor_origin, Eigen::Vector3f::Zero());
  EXPECT_TRUE(cloud.points.allFinite());
  // Bounding box from SOURCES.md (camera frame, metres).
  EXPECT_NEAR(cloud.points.row(2).minCoeff(), 0.501f, 0.001f);
  EXPECT_NEAR(cloud.points.row(2).maxCoeff(), 2.063f, 0.001f);
  EXPECT_TRUE(std::is_sorted(cloud.source_index.begin(), cloud.source_index.end()));
  EXPECT_EQ(find_by_original_index(cloud, cloud.source_index[1000]), 1000u);
}

TEST(CloudIo, ReadsTheMilkCarton) {
  const PointCloud milk = read_point_cloud(GRASPD_DATA_DIR "/clouds/milk.pcd");
  EXPECT_EQ(milk.size(), 13704u);
  const Eigen::Vector3f extent =
      milk.points.rowwise().maxCoeff() - milk.points.rowwise().minCoeff();
  EXPECT_NEAR(extent.x(), 0.154f, 0.002f);
  EXPECT_NEAR(extent.y(), 0.252f, 0.002f);
}

pcl::PointCloud<pcl::PointNormal> random_pcl_cloud() {
  pcl::PointCloud<pcl::PointNormal> c;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 500; ++i) {
    pcl::PointNormal p;
    p.x = u(rng), p.y = u(rng), p.z = u(rng);
    Eigen::Vector3f n(u(rng), u(rng), u(rng));
    n.normalize();
    p.normal_x = n.x(), p.normal_y = n.y(), p.normal_z = n.z();
    p.curvature = u(rng);
    if (i % 50 == 7) p.x = std::numeric_limits<float>::quiet_NaN();  // to be dropped
    c.push_back(p);
  }
  c.is_dense = false;
  c.sensor_origin_ = Eigen::Vector4f(0.5f, -0.25f, 2.0f, 0.0f);
  return c;
}

void expect_matches(const PointCloud& ours, const pcl::PointCloud<pcl::PointNormal>& theirs,
                    bool normals) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < theirs.size(); ++i) {
    if (!std::isfinite(theirs[i].x)) continue;
    ASSERT_LT(k, ours.size());
    EXPECT_EQ(ours.source_index[k], i);
    EXPECT_EQ(ours.points.col(static_cast<Eigen::Index>(k)), theirs[i].getVector3fMap());
    if (normals) {
      EXPECT_EQ(ours.normals.col(static_cast<Eigen::Index>(k)), theirs[i].getNormalVector3fMap());
    }
    ++k;
  }
  EXPECT_EQ(k, ours.size());
}

TEST(CloudIo, PcdDecoderAgreesWithPclInEveryEncoding) {
  const auto original = random_pcl_cloud();
  const std::string dir = testing::TempDir();
  pcl::PCDWriter writer;
  for (const char* encoding : {"ascii", "binary", "binary_compressed"}) {
    const std::string path = dir + "/pcl_" + encoding + ".pcd";
    if (std::string(encoding) == "ascii") writer.writeASCII(path, original, 9);
    if (std::string(encoding) == "binary") writer.writeBinary(path, original);
    if (std::string(encoding) == "binary_compressed") writer.writeBinaryCompressed(path, original);
    pcl::PointCloud<pcl::PointNormal> pcl_read;
    ASSERT_EQ(pcl::io::loadPCDFile(path, pcl_read), 0);
    CloudLoadReport report;
    const PointCloud ours = read_point_cloud(path, &report);
    SCOPED_TRACE(encoding);
    EXPECT_TRUE(report.file_has_normals);
    EXPECT_EQ(report.dropped_non_finite, 10u);
    ASSERT_TRUE(ours.sensor_origin.has_value());
    EXPECT_EQ(*ours.sensor_origin, Eigen::Vector3f(0.5f, -0.25f, 2.0f));
    expect_matches(ours, pcl_read, true);
  }
}

TEST(CloudIo, PlyDecoderAgreesWithPcl) {
  const auto original = random_pcl_cloud();
  const std::string dir = testing::TempDir();
  pcl::PLYWriter writer;
  for (const bool binary : {false, true}) {
    const std::string path = dir + (binary ? "/pcl_binary.ply" : "/pcl_ascii.ply");
    ASSERT_EQ(writer.write(path, original, binary), 0);
    pcl::PointCloud<pcl::PointNormal> pcl_read;
    ASSERT_EQ(pcl::io::loadPLYFile(path, pcl_read), 0);
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const PointCloud ours = read_point_cloud(path);
    EXPECT_FALSE(ours.sensor_origin.has_value());
    expect_matches(ours, pcl_read, true);
  }
}

TEST(CloudIo, OurPcdWriterIsReadableByPclAndByUs) {
  PointCloud cloud;
  cloud.points = Eigen::Matrix3Xf::Random(3, 100);
  cloud.normals = Eigen::Matrix3Xf::Random(3, 100).colwise().normalized();
  cloud.sensor_origin = Eigen::Vector3f(1, 2, 3);
  const std::string path = testing::TempDir() + "/ours.pcd";
  write_point_cloud_pcd(path, cloud);
  const PointCloud back = read_point_cloud(path);
  EXPECT_EQ(back.points, cloud.points);
  EXPECT_EQ(back.normals, cloud.normals);
  EXPECT_EQ(*back.sensor_origin, *cloud.sensor_origin);
  pcl::PointCloud<pcl::PointNormal> pcl_read;
  ASSERT_EQ(pcl::io::loadPCDFile(path, pcl_read), 0);
  ASSERT_EQ(pcl_read.size(), 100u);
  EXPECT_EQ(pcl_read[42].getNormalVector3fMap(), cloud.normals.col(42));
}

TEST(CloudIo, OrganisedWritesKeepPixelIndices) {
  PointCloud cloud;
  cloud.points = Eigen::Matrix3Xf::Random(3, 3);
  cloud.source_index = {0, 5, 11};  // pixels of a 4 × 3 image
  const std::string path = testing::TempDir() + "/organised.pcd";
  write_point_cloud_pcd(path, cloud, CloudFileLayout::image(4, 3));
  CloudLoadReport report;
  const PointCloud back = read_point_cloud(path, &report);
  EXPECT_EQ(report.points_in_file, 12u);
  EXPECT_EQ(back.source_index, cloud.source_index);
  EXPECT_EQ(back.points, cloud.points);
  pcl::PointCloud<pcl::PointXYZ> pcl_read;
  ASSERT_EQ(pcl::io::loadPCDFile(path, pcl_read), 0);
  EXPECT_EQ(pcl_read.width, 4u);
  EXPECT_EQ(pcl_read.height, 3u);
  cloud.source_index = {0, 5, 12};
  EXPECT_THROW(write_point_cloud_pcd(path, cloud, CloudFileLayout::image(4, 3)),
               std::runtime_error);
}

// A Kinect-like organised frame with colour, as PCL writes it in each encoding: read, given new
// normals and written back, it keeps its rows and columns, every pixel's colour and its points,
// so an index names the same pixel in both files.
TEST(CloudIo, OrganisedFramesKeepTheirShapeAndOtherFields) {
  pcl::PointCloud<pcl::PointXYZRGBNormal> frame(5, 4);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (std::size_t i = 0; i < frame.size(); ++i) {
    auto& p = frame[i];
    p.x = u(rng), p.y = u(rng), p.z = 1.0f + u(rng);
    if (i % 7 == 3) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();  // no depth
    p.getNormalVector3fMap() = Eigen::Vector3f(u(rng), u(rng), 1.0f).normalized();
    p.r = static_cast<std::uint8_t>(i * 11), p.g = static_cast<std::uint8_t>(255 - i), p.b = 7;
    p.curvature = 0.5f;
  }
  frame.is_dense = false;
  pcl::PCDWriter writer;
  for (const std::string encoding : {"ascii", "binary", "binary_compressed"}) {
    SCOPED_TRACE(encoding);
    const std::string in = testing::TempDir() + "/frame_" + encoding + ".pcd";
    if (encoding == "ascii") writer.writeASCII(in, frame, 9);
    if (encoding == "binary") writer.writeBinary(in, frame);
    if (encoding == "binary_compressed") writer.writeBinaryCompressed(in, frame);
    CloudLoadReport report;
    PointCloud cloud = read_point_cloud(in, &report);
    EXPECT_EQ(report.layout.width, 5u);
    EXPECT_EQ(report.layout.height, 4u);
    ASSERT_EQ(report.layout.other_fields.size(), 2u);  // rgb and curvature, not PCL's padding
    EXPECT_EQ(report.layout.other_fields[0].name, "rgb");
    EXPECT_EQ(report.layout.other_fields[1].name, "curvature");
    cloud.normals = -cloud.normals;  // "new" normals
    CloudFileLayout layout = report.layout;
    EXPECT_TRUE(remove_field(layout, "curvature"));
    EXPECT_FALSE(remove_field(layout, "curvature"));
    const std::string out = testing::TempDir() + "/frame_" + encoding + "_out.pcd";
    write_point_cloud_pcd(out, cloud, layout);
    pcl::PCLPointCloud2 fields;
    ASSERT_EQ(pcl::io::loadPCDFile(out, fields), 0);
    std::string names;
    for (const auto& f : fields.fields) names += f.name + " ";
    EXPECT_EQ(names, "x y z normal_x normal_y normal_z rgb ");
    pcl::PointCloud<pcl::PointXYZRGBNormal> back;
    ASSERT_EQ(pcl::io::loadPCDFile(out, back), 0);
    ASSERT_EQ(back.width, 5u);
    ASSERT_EQ(back.height, 4u);
    for (std::size_t i = 0; i < frame.size(); ++i) {
      EXPECT_EQ(back[i].rgba, frame[i].rgba) << i;
      if (i % 7 == 3) {
        EXPECT_TRUE(std::isnan(back[i].x)) << i;
        continue;
      }
      EXPECT_EQ(back[i].getVector3fMap(), frame[i].getVector3fMap()) << i;
      EXPECT_EQ(back[i].getNormalVector3fMap(), -frame[i].getNormalVector3fMap()) << i;
    }
    // Unorganised, the kept points carry their own pixel's colour.
    CloudFileLayout flat = layout;
    flat.width = 0;
    flat.height = 1;
    write_point_cloud_pcd(out, cloud, flat);
    pcl::PointCloud<pcl::PointXYZRGBNormal> flat_back;
    ASSERT_EQ(pcl::io::loadPCDFile(out, flat_back), 0);
    ASSERT_EQ(flat_back.size(), cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i)
      EXPECT_EQ(flat_back[i].rgba, frame[cloud.original_index(i)].rgba) << i;
  }
}

// A coloured PLY, as PCL writes it (ascii and binary): its colour properties are carried to
// the PCD graspd writes, value for value.
TEST(CloudIo, PlyColoursAreCarriedToThePcd) {
  pcl::PointCloud<pcl::PointXYZRGB> coloured;
  for (int i = 0; i < 30; ++i) {
    pcl::PointXYZRGB p;
    p.x = 0.01f * static_cast<float>(i), p.y = 0.002f * static_cast<float>(i % 7), p.z = 0.5f;
    p.r = static_cast<std::uint8_t>(8 * i), p.g = static_cast<std::uint8_t>(200 - i), p.b = 9;
    coloured.push_back(p);
  }
  pcl::PLYWriter writer;
  for (const bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const std::string ply = testing::TempDir() + (binary ? "/colours_b.ply" : "/colours_a.ply");
    ASSERT_EQ(writer.write(ply, coloured, binary), 0);
    CloudLoadReport report;
    const PointCloud cloud = read_point_cloud(ply, &report);
    std::string names;
    for (const CloudField& f : report.layout.other_fields) names += f.name + " ";
    ASSERT_NE(names.find("red green blue"), std::string::npos) << names;
    const std::string pcd = testing::TempDir() + "/colours.pcd";
    write_point_cloud_pcd(pcd, cloud, report.layout);
    CloudLoadReport back;
    read_point_cloud(pcd, &back);
    EXPECT_EQ(back.layout.other_values, report.layout.other_values);
    pcl::PCLPointCloud2 fields;
    ASSERT_EQ(pcl::io::loadPCDFile(pcd, fields), 0);
    ASSERT_EQ(fields.width, 30u);
    // The red of point 3 as PCL reads it from our PCD.
    int red = -1;
    for (const auto& f : fields.fields)
      if (f.name == "red") red = fields.data[3 * fields.point_step + f.offset];
    EXPECT_EQ(red, 24);
  }
}

}  // namespace
}  // namespace graspd
