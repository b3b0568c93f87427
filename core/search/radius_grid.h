// radius_grid.h — fixed-radius neighbour search on a uniform grid of cubic cells.
//
// The cell edge is chosen equal to the largest radius that will be queried, so every neighbour
// of a point lies in the 3 × 3 × 3 block of cells around the point's own cell. Points are
// bucketed by cell and each cell's points are stored contiguously (in increasing point index),
// which lets callers gather a block of cells once and reuse it for every query point inside the
// centre cell. Positions are metres in the cloud frame.
//
// Construction is O(n log n); the grid keeps no reference to the input matrix. A built grid is
// immutable and safe to query from many threads at once.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace graspd {

class RadiusGrid {
 public:
  struct Cell {
    std::uint64_t key;    // packed integer cell coordinates
    std::uint32_t begin;  // range in point_order()
    std::uint32_t end;
  };

  // Throws std::invalid_argument when cell_size_m is not a positive finite number, or when the
  // cloud's extent divided by cell_size_m exceeds 2^20 cells along an axis.
  RadiusGrid(const Eigen::Matrix3Xf& points, float cell_size_m);

  [[nodiscard]] float cell_size_m() const { return cell_size_m_; }
  [[nodiscard]] const std::vector<Cell>& cells() const { return cells_; }
  // Point indices grouped by cell, cells in key order, indices increasing within a cell.
  [[nodiscard]] const std::vector<std::uint32_t>& point_order() const { return order_; }
  // Index into cells() of the cell holding point `i`.
  [[nodiscard]] std::uint32_t cell_of_point(std::uint32_t i) const { return point_cell_[i]; }

  // Indices (into cells()) of the existing cells among the 27 around cell `c`, centre included,
  // in increasing key order (dx, then dy, then dz from −1 to +1). Returns the count written.
  int neighbour_cells(std::uint32_t c, std::array<std::uint32_t, 27>& out) const;

  // Appends to `out` the indices of all points p with |p − query|² < radius_m², in a fixed
  // order. radius_m must not exceed cell_size_m().
  void radius_search(const Eigen::Matrix3Xf& points, const Eigen::Vector3f& query, float radius_m,
                     std::vector<std::uint32_t>& out) const;

 private:
  [[nodiscard]] std::array<std::int64_t, 3> coords_of(const Eigen::Vector3f& p) const;
  [[nodiscard]] static std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z);
  void collect_block(const std::array<std::int64_t, 3>& centre, std::array<std::uint32_t, 27>& out,
                     int& count) const;

  float cell_size_m_;
  Eigen::Vector3f origin_;  // lower corner of the grid (cloud minimum, shifted by one cell)
  std::vector<Cell> cells_;
  std::vector<std::uint32_t> order_;
  std::vector<std::uint32_t> point_cell_;
};

}  // namespace graspd
