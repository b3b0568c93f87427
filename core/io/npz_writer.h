// npz_writer.h — NumPy's .npz: a zip archive of .npy arrays, written as a stream.
//
// Members are stored (no compression), each written in one or more pieces after its header, so
// a large array never has to be held in memory; sizes are given up front and the CRC-32 follows
// each member in a data descriptor, so the stream is never rewound. numpy.load reads the result
// (no pickling: only plain dtypes). Archives and members are limited to 4 GiB (no ZIP64); a
// bigger one is refused before anything is written. Little-endian hosts only. Not thread-safe.
#pragma once

#include <cstdint>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace graspd {

// The .npy header of a C-order array: `descr` as NumPy spells it ("<f4", "<u4", "|u1",
// "|S12"), `shape` its dimensions (empty for a 0-d array).
std::string npy_header(std::string_view descr, std::span<const std::size_t> shape);

class NpzWriter {
 public:
  explicit NpzWriter(std::ostream& out);

  // Starts member NAME.npy of `data_bytes` bytes after `npy_header`; write() then takes exactly
  // that many bytes, in pieces. Throws std::invalid_argument when a member is still open or the
  // member would not fit in 4 GiB.
  void begin(const std::string& name, const std::string& npy_header, std::uint64_t data_bytes);
  void write(const void* data, std::size_t bytes);
  // begin() + write() + the member's end for a whole array at once.
  void add(const std::string& name, const std::string& npy_header, const void* data,
           std::size_t bytes);
  // Writes the central directory; throws std::logic_error when the open member is short.
  void finish();

 private:
  struct Member {
    std::string name;
    std::uint32_t crc = 0, size = 0, offset = 0;
  };
  void put(const void* data, std::size_t bytes);
  void end_member();

  std::ostream& out_;
  std::uint64_t position_ = 0;
  std::vector<Member> members_;
  bool open_ = false;
  std::uint64_t remaining_ = 0;
  std::uint32_t crc_state_ = 0;
};

}  // namespace graspd
