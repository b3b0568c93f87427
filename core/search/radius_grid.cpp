// radius_grid.cpp — building and querying the uniform cell grid.
#include "core/search/radius_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace graspd {
namespace {
constexpr int kAxisBits = 21;
constexpr std::int64_t kAxisLimit = std::int64_t{1} << kAxisBits;

struct Entry {
  std::uint64_t key;
  std::uint32_t index;
};

// Sorts by key with equal keys in their input order (increasing index): a stable LSD radix
// sort, 11 bits per pass over bits [low_bit, 64) of key(e), a pass skipped when every key has
// the same digit there. The order is the one a comparison sort by (key, index) gives, several
// times faster on a frame.
template <class T, class Key>
void sort_by_key(std::vector<T>& entries, int low_bit, Key key) {
  constexpr int kDigitBits = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigitBits;
  std::vector<T> buffer(entries.size());
  std::vector<std::size_t> start(kBuckets);
  for (int shift = low_bit; shift < 64; shift += kDigitBits) {
    std::fill(start.begin(), start.end(), 0);
    for (const T& e : entries) ++start[(key(e) >> shift) & (kBuckets - 1)];
    if (std::find(start.begin(), start.end(), entries.size()) != start.end()) continue;
    std::size_t sum = 0;
    for (std::size_t& s : start) sum += std::exchange(s, sum);
    for (const T& e : entries) buffer[start[(key(e) >> shift) & (kBuckets - 1)]++] = e;
    entries.swap(buffer);
  }
}

// Bits that hold the numbers 0 … count − 1.
int bits_for(std::int64_t count) {
  int bits = 0;
  while ((std::int64_t{1} << bits) < count) ++bits;
  return bits;
}
}  // namespace

std::uint64_t RadiusGrid::pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (static_cast<std::uint64_t>(x) << (2 * kAxisBits)) |
         (static_cast<std::uint64_t>(y) << kAxisBits) | static_cast<std::uint64_t>(z);
}

std::array<std::int64_t, 3> RadiusGrid::coords_of(const Eigen::Vector3f& p) const {
  std::array<std::int64_t, 3> c{};
  // Clamped so that far-away queries map to (absent) cells just outside the grid instead of
  // overflowing the integer conversion.
  constexpr float kMax = static_cast<float>(kAxisLimit + 1);
  for (int a = 0; a < 3; ++a)
    c[a] = static_cast<std::int64_t>(
        std::clamp(std::floor((p[a] - origin_[a]) / cell_size_m_), -2.0f, kMax));
  return c;
}

RadiusGrid::RadiusGrid(const Eigen::Matrix3Xf& points, float cell_size_m)
    : cell_size_m_(cell_size_m) {
  if (!(cell_size_m > 0.0f) || !std::isfinite(cell_size_m))
    throw std::invalid_argument("neighbour grid: the cell size must be a positive number, got " +
                                std::to_string(cell_size_m));
  const auto n = static_cast<std::uint32_t>(points.cols());
  origin_ = Eigen::Vector3f::Zero();
  if (n > 0) {
    // One empty cell of margin on the low side keeps every neighbour coordinate non-negative.
    origin_ = points.rowwise().minCoeff().array() - cell_size_m;
    const Eigen::Vector3f extent = points.rowwise().maxCoeff() - origin_;
    for (int a = 0; a < 3; ++a)
      if (extent[a] / cell_size_m >= static_cast<float>(kAxisLimit - 2))
        throw std::invalid_argument("neighbour grid: radius " + std::to_string(cell_size_m) +
                                    " m is too small for a cloud " + std::to_string(extent[a]) +
                                    " m across");
  }
  // Points in increasing order within a cell. When the grid's coordinates fit 32 bits, they
  // are packed (x, y, z, in key order) above the point index into one 64-bit word and only the
  // upper half is sorted: half the bytes of the general (key, index) entries, which a frame's
  // page faults and sort passes pay for.
  std::array<int, 3> bits{};
  if (n > 0) {
    const auto top = coords_of(points.rowwise().maxCoeff());
    for (int a = 0; a < 3; ++a) bits[static_cast<std::size_t>(a)] = bits_for(top[a] + 1);
  }
  const int z_bits = bits[2], yz_bits = bits[1] + bits[2];
  // Cells and order_ from the sorted points: the cell key and point index of the k-th.
  const auto group = [&](auto key_at, auto index_at) {
    order_.resize(n);
    point_cell_.resize(n);
    for (std::uint32_t k = 0; k < n;) {
      const std::uint64_t key = key_at(k);
      const auto cell = static_cast<std::uint32_t>(cells_.size());
      std::uint32_t end = k;
      for (; end < n && key_at(end) == key; ++end) {
        order_[end] = index_at(end);
        point_cell_[order_[end]] = cell;
      }
      cells_.push_back({key, k, end});
      k = end;
    }
  };
  if (yz_bits + bits[0] <= 32) {
    std::vector<std::uint64_t> packed(n);
    for (std::uint32_t i = 0; i < n; ++i) {
      const auto c = coords_of(points.col(i));
      const auto compact = (static_cast<std::uint64_t>(c[0]) << yz_bits) |
                           (static_cast<std::uint64_t>(c[1]) << z_bits) |
                           static_cast<std::uint64_t>(c[2]);
      packed[i] = compact << 32 | i;
    }
    sort_by_key(packed, 32, [](std::uint64_t e) { return e; });
    const std::uint64_t z_mask = (std::uint64_t{1} << z_bits) - 1;
    const std::uint64_t y_mask = (std::uint64_t{1} << bits[1]) - 1;
    group(
        [&](std::uint32_t k) {
          const std::uint64_t compact = packed[k] >> 32;
          return pack(static_cast<std::int64_t>(compact >> yz_bits),
                      static_cast<std::int64_t>((compact >> z_bits) & y_mask),
                      static_cast<std::int64_t>(compact & z_mask));
        },
        [&](std::uint32_t k) { return static_cast<std::uint32_t>(packed[k]); });
  } else {
    std::vector<Entry> entries(n);
    for (std::uint32_t i = 0; i < n; ++i) {
      const auto c = coords_of(points.col(i));
      entries[i] = {pack(c[0], c[1], c[2]), i};
    }
    sort_by_key(entries, 0, [](const Entry& e) { return e.key; });
    group([&](std::uint32_t k) { return entries[k].key; },
          [&](std::uint32_t k) { return entries[k].index; });
  }
}

void RadiusGrid::collect_block(const std::array<std::int64_t, 3>& centre,
                               std::array<std::uint32_t, 27>& out, int& count) const {
  count = 0;
  for (std::int64_t dx = -1; dx <= 1; ++dx)
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      const std::int64_t x = centre[0] + dx, y = centre[1] + dy;
      if (x < 0 || y < 0 || x >= kAxisLimit || y >= kAxisLimit) continue;
      // Keys are ordered x-major, then y, then z: the column z−1…z+1 is one binary search
      // followed by a short forward scan.
      const std::int64_t z_low = std::max<std::int64_t>(centre[2] - 1, 0);
      const std::int64_t z_high = std::min<std::int64_t>(centre[2] + 1, kAxisLimit - 1);
      const std::uint64_t low = pack(x, y, z_low), high = pack(x, y, z_high);
      auto it = std::lower_bound(cells_.begin(), cells_.end(), low,
                                 [](const Cell& c, std::uint64_t k) { return c.key < k; });
      for (; it != cells_.end() && it->key <= high; ++it)
        out[static_cast<std::size_t>(count++)] = static_cast<std::uint32_t>(it - cells_.begin());
    }
}

int RadiusGrid::neighbour_cells(std::uint32_t c, std::array<std::uint32_t, 27>& out) const {
  const std::uint64_t key = cells_[c].key;
  const std::uint64_t mask = (std::uint64_t{1} << kAxisBits) - 1;
  const std::array<std::int64_t, 3> centre{static_cast<std::int64_t>(key >> (2 * kAxisBits)),
                                           static_cast<std::int64_t>((key >> kAxisBits) & mask),
                                           static_cast<std::int64_t>(key & mask)};
  int count = 0;
  collect_block(centre, out, count);
  return count;
}

void RadiusGrid::radius_search(const Eigen::Matrix3Xf& points, const Eigen::Vector3f& query,
                               float radius_m, std::vector<std::uint32_t>& out) const {
  if (radius_m > cell_size_m_ * 1.0001f)
    throw std::invalid_argument("neighbour grid: query radius exceeds the cell size");
  std::array<std::uint32_t, 27> block{};
  int count = 0;
  collect_block(coords_of(query), block, count);
  const float r2 = radius_m * radius_m;
  for (int b = 0; b < count; ++b) {
    const Cell& cell = cells_[block[static_cast<std::size_t>(b)]];
    for (std::uint32_t k = cell.begin; k < cell.end; ++k) {
      const std::uint32_t i = order_[k];
      if ((points.col(i) - query).squaredNorm() < r2) out.push_back(i);
    }
  }
}

}  // namespace graspd
