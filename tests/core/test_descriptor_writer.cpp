// CSV, JSON, .npy and .npz encodings of a DescriptorSet, and the sidecar of the rows.
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>

#include "core/io/descriptor_writer.h"
#include "core/io/npz_writer.h"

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
  EXPECT_EQ(descriptor_format_of_path("d.npz"), DescriptorFormat::npz);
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

TEST(DescriptorWriter, JsonCarriesTheParametersAndTheSidecarTheRows) {
  std::ostringstream out;
  DescriptorStreamWriter writer(out, DescriptorFormat::json, "dch", 3, 2, R"({"preset":"p"})");
  EXPECT_THROW((void)writer.sidecar_json("x"), std::logic_error);  // before finish()
  writer.write(small_set(), {kIndex, kAngles});
  writer.finish();
  EXPECT_NE(out.str().find("\"count\":2,\"parameters\":{\"preset\":\"p\"},\"descriptors\""),
            std::string::npos)
      << out.str();
  EXPECT_EQ(writer.sidecar_json("a\"b.json"),
            "{\"file\":\"a\\\"b.json\",\"format\":\"json\",\"method\":\"dch\",\"shape\":[2,3],"
            "\"parameters\":{\"preset\":\"p\"},\n\"index\":[7,9],\n\"angle_deg\":[0,45],\n"
            "\"status\":[\"ok\",\"degenerate_frame\"]}\n");
}

// The zip structure numpy.load relies on: local headers, data descriptors whose CRC-32 is that
// of the member, and a central directory that names every member (NumPy reads the file in
// DescribeCli.FilesSayWhatTheyHold).
TEST(DescriptorWriter, NpzMembersAndChecksums) {
  const std::string npz = encode(DescriptorFormat::npz);
  ASSERT_EQ(npz.compare(0, 4, "PK\x03\x04"), 0);
  for (const char* member : {"descriptors.npy", "index.npy", "angle_deg.npy", "status.npy",
                             "status_names.npy", "parameters.npy"})
    EXPECT_NE(npz.find(member), std::string::npos) << member;
  EXPECT_EQ(npz.compare(npz.size() - 22, 4, "PK\x05\x06"), 0);      // end of central directory
  EXPECT_EQ(static_cast<unsigned char>(npz[npz.size() - 12]), 6u);  // members
  // The first member's data descriptor holds the CRC-32 of its bytes: check it independently.
  const std::size_t name_length = static_cast<unsigned char>(npz[26]);
  const std::size_t data = 30 + name_length;
  const std::size_t descriptor = npz.find("PK\x07\x08", data);
  ASSERT_NE(descriptor, std::string::npos);
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = data; i < descriptor; ++i) {
    crc ^= static_cast<unsigned char>(npz[i]);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  crc ^= 0xFFFFFFFFu;
  std::uint32_t stored = 0, size = 0;
  std::memcpy(&stored, npz.data() + descriptor + 4, 4);
  std::memcpy(&size, npz.data() + descriptor + 8, 4);
  EXPECT_EQ(stored, crc);
  EXPECT_EQ(size, descriptor - data);
  EXPECT_EQ(encode(DescriptorFormat::npz), npz);  // the same bytes every time
}

TEST(NpzWriter, RefusesWhatAZipWithoutZip64CannotHoldAndShortMembers) {
  std::ostringstream out;
  NpzWriter npz(out);
  EXPECT_THROW(npz.begin("huge", npy_header("<f4", {}), 5ull << 30), std::invalid_argument);
  EXPECT_TRUE(out.str().empty());  // refused before anything was written
  npz.begin("short", npy_header("|u1", {}), 4);
  npz.write("ab", 2);
  EXPECT_THROW(npz.write("abc", 3), std::invalid_argument);
  EXPECT_THROW(npz.finish(), std::logic_error);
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
