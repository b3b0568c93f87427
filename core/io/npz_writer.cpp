// npz_writer.cpp — .npy headers and a stored-zip stream (PKWARE APPNOTE 4.3: local headers with
// data descriptors, then the central directory). Dates are fixed at 1980-01-01, so the same
// arrays give the same bytes.
#include "core/io/npz_writer.h"

#include <array>
#include <bit>
#include <limits>
#include <stdexcept>

namespace graspd {
namespace {

static_assert(std::endian::native == std::endian::little, "npz writer assumes little endian");

constexpr std::uint32_t kLocalHeader = 0x04034b50, kDataDescriptor = 0x08074b50,
                        kCentralHeader = 0x02014b50, kEndOfDirectory = 0x06054b50;
constexpr std::uint16_t kVersion = 20, kFlagDataDescriptor = 0x0008, kDosDate1980 = 0x21;
constexpr std::uint64_t kZipLimit = std::numeric_limits<std::uint32_t>::max();

const std::array<std::uint32_t, 256>& crc_table() {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

std::uint32_t crc_update(std::uint32_t state, const void* data, std::size_t bytes) {
  const auto& table = crc_table();
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) state = table[(state ^ p[i]) & 0xffu] ^ (state >> 8);
  return state;
}

// Little-endian fields of a zip record.
class Record {
 public:
  Record& u16(std::uint16_t v) { return raw(&v, 2); }
  Record& u32(std::uint32_t v) { return raw(&v, 4); }
  Record& text(const std::string& s) { return raw(s.data(), s.size()); }
  const std::string& bytes() const { return bytes_; }

 private:
  Record& raw(const void* p, std::size_t n) {
    bytes_.append(static_cast<const char*>(p), n);
    return *this;
  }
  std::string bytes_;
};

}  // namespace

std::string npy_header(std::string_view descr, std::span<const std::size_t> shape) {
  std::string header = "{'descr': '";
  header += descr;
  header += "', 'fortran_order': False, 'shape': (";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i) header += ", ";
    header += std::to_string(shape[i]);
  }
  if (shape.size() == 1) header += ',';
  header += "), }";
  // Magic (6) + version (2) + length (2) + header + '\n' must be a multiple of 64 bytes.
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  const auto length = static_cast<std::uint16_t>(header.size());
  const char preamble[10] = {'\x93',
                             'N',
                             'U',
                             'M',
                             'P',
                             'Y',
                             '\x01',
                             '\x00',
                             static_cast<char>(length & 0xff),
                             static_cast<char>(length >> 8)};
  return std::string(preamble, 10) + header;
}

NpzWriter::NpzWriter(std::ostream& out) : out_(out) {}

void NpzWriter::put(const void* data, std::size_t bytes) {
  out_.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  if (!out_) throw std::runtime_error("writing the .npz failed (disk full or closed pipe?)");
  position_ += bytes;
}

void NpzWriter::begin(const std::string& name, const std::string& npy_header,
                      std::uint64_t data_bytes) {
  if (open_) throw std::invalid_argument("npz: member " + members_.back().name + " is still open");
  const std::string file = name + ".npy";
  const std::uint64_t size = npy_header.size() + data_bytes;
  // This member, its records, and the central directory must all stay below 4 GiB.
  if (position_ + size + 1024 * (members_.size() + 2) > kZipLimit)
    throw std::invalid_argument("npz: " + file + " (" + std::to_string(size) +
                                " bytes) would pass the 4 GiB limit of a zip without ZIP64; "
                                "write .npy instead");
  members_.push_back(
      {file, 0, static_cast<std::uint32_t>(size), static_cast<std::uint32_t>(position_)});
  Record local;
  local.u32(kLocalHeader).u16(kVersion).u16(kFlagDataDescriptor).u16(0).u16(0).u16(kDosDate1980);
  local.u32(0).u32(0).u32(0);  // CRC and sizes: in the data descriptor
  local.u16(static_cast<std::uint16_t>(file.size())).u16(0).text(file);
  put(local.bytes().data(), local.bytes().size());
  open_ = true;
  remaining_ = size;
  crc_state_ = 0xFFFFFFFFu;
  write(npy_header.data(), npy_header.size());
}

void NpzWriter::write(const void* data, std::size_t bytes) {
  if (!open_ || bytes > remaining_)
    throw std::invalid_argument("npz: more bytes than the member was declared with");
  crc_state_ = crc_update(crc_state_, data, bytes);
  put(data, bytes);
  remaining_ -= bytes;
  if (remaining_ == 0) end_member();
}

void NpzWriter::end_member() {
  Member& m = members_.back();
  m.crc = crc_state_ ^ 0xFFFFFFFFu;
  Record descriptor;
  descriptor.u32(kDataDescriptor).u32(m.crc).u32(m.size).u32(m.size);
  put(descriptor.bytes().data(), descriptor.bytes().size());
  open_ = false;
}

void NpzWriter::add(const std::string& name, const std::string& npy_header, const void* data,
                    std::size_t bytes) {
  begin(name, npy_header, bytes);
  if (bytes > 0) write(data, bytes);
}

void NpzWriter::finish() {
  if (open_)
    throw std::logic_error("npz: member " + members_.back().name + " is " +
                           std::to_string(remaining_) + " bytes short");
  const auto directory_offset = static_cast<std::uint32_t>(position_);
  Record directory;
  for (const Member& m : members_) {
    directory.u32(kCentralHeader).u16(kVersion).u16(kVersion).u16(kFlagDataDescriptor).u16(0);
    directory.u16(0).u16(kDosDate1980).u32(m.crc).u32(m.size).u32(m.size);
    directory.u16(static_cast<std::uint16_t>(m.name.size())).u16(0).u16(0).u16(0).u16(0).u32(0);
    directory.u32(m.offset).text(m.name);
  }
  const auto count = static_cast<std::uint16_t>(members_.size());
  Record end;
  end.u32(kEndOfDirectory).u16(0).u16(0).u16(count).u16(count);
  end.u32(static_cast<std::uint32_t>(directory.bytes().size())).u32(directory_offset).u16(0);
  put(directory.bytes().data(), directory.bytes().size());
  put(end.bytes().data(), end.bytes().size());
  out_.flush();
}

}  // namespace graspd
