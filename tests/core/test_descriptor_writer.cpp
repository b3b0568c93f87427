// CSV, JSON and .npy encodings of a DescriptorSet.
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>

#include "core/io/descriptor_writer.h"

namespace graspd {
namespace {

DescriptorSet small_set() {
  DescriptorSet set;
  set.values.resize(3, 2);
  set.values.col(0) << 0.5f, 0.0f, 0.25f;
  set.values.col(1).setConstant(std::nanf(""));
  set.status = {DescriptorStatus::ok, DescriptorStatus::degenerate_frame};
  return set;
}

const std::vector<std::uint32_t> kIndex{7, 9};
const std::vector<float> kAngles{0.0f, 45.0f};

std::string encode(DescriptorFormat format) {
  std::ostringstream out;
  write_descriptors(out, format, small_set(), {kIndex, kAngles}, "dch");
  return out.str();
}

TEST(DescriptorWriter, FormatOfAPathIsItsExtension) {
  EXPECT_EQ(descriptor_format_of_path("out/d.npy"), DescriptorFormat::npy);
  EXPECT_EQ(descriptor_format_of_path("d.json"), DescriptorFormat::json);
  EXPECT_EQ(descriptor_format_of_path("/a.b/d.csv"), DescriptorFormat::csv);
  for (const char* none : {"d", "d.txt", "npy", "/a.npy/d", "d.npy.gz", ""})
    EXPECT_FALSE(descriptor_format_of_path(none).has_value()) << none;
}

TEST(DescriptorWriter, Csv) {
  EXPECT_EQ(encode(DescriptorFormat::csv),
            "index,angle_deg,v0,v1,v2\n7,0,0.5,0,0.25\n9,45,nan,nan,nan\n");
}

TEST(DescriptorWriter, Json) {
  EXPECT_EQ(encode(DescriptorFormat::json),
            "{\"method\":\"dch\",\"dim\":3,\"count\":2,\"descriptors\":[\n"
            "{\"index\":7,\"angle_deg\":0,\"status\":\"ok\",\"values\":[0.5,0,0.25]},\n"
            "{\"index\":9,\"angle_deg\":45,\"status\":\"degenerate_frame\",\"values\":null}\n],"
            "\"invalid\":1}\n");
}

TEST(DescriptorWriter, NpyHeaderAndPayload) {
  const std::string npy = encode(DescriptorFormat::npy);
  ASSERT_EQ(npy.compare(0, 6, "\x93NUMPY"), 0);
  const std::size_t header_length =
      static_cast<unsigned char>(npy[8]) | (static_cast<unsigned char>(npy[9]) << 8);
  EXPECT_EQ((10 + header_length) % 64, 0u);
  const std::string header = npy.substr(10, header_length);
  EXPECT_NE(header.find("'descr': '<f4'"), std::string::npos);
  EXPECT_NE(header.find("'shape': (2, 3)"), std::string::npos);
  ASSERT_EQ(npy.size(), 10 + header_length + 6 * sizeof(float));
  float first[3];
  std::memcpy(first, npy.data() + 10 + header_length, sizeof first);
  EXPECT_EQ(first[0], 0.5f);
  EXPECT_EQ(first[2], 0.25f);
}

TEST(DescriptorWriter, MismatchedRowsAreRejected) {
  std::ostringstream out;
  const std::vector<std::uint32_t> one{1};
  EXPECT_THROW(write_descriptors(out, DescriptorFormat::csv, small_set(), {one, kAngles}, "dch"),
               std::invalid_argument);
  EXPECT_FALSE(parse_descriptor_format("xml").has_value());
}

}  // namespace
}  // namespace graspd
