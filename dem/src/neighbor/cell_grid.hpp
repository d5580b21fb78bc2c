#pragma once
// Uniform cell grid over axis-aligned boxes, stored as a hash of the occupied
// cells only, so a scene of any extent (a fiber that fell far away, a tall
// pouring column) costs memory proportional to the number of boxes, not to
// the volume of the bounding box.
//
// Each box is binned by its LOWER corner. When the cell size h is at least
// the width of every box, two overlapping boxes have lower corners closer
// than h on every axis, so their cells differ by at most one on every axis:
// the 27 cells around a box's cell hold every box that can overlap it, and
// each box sits in exactly one cell (no duplicates to remove). Boxes that span
// several cells are therefore handled without being inserted several times.
//
// Occupied cells are numbered in order of their key (z, then y, then x), so
// the three cells ix-1, ix, ix+1 of one (iy, iz) row are consecutive and their
// boxes form ONE contiguous range of sorted_items(): a query reads 9 ranges
// instead of 27 cells.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace fiberdem::neighbor {

struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
};

class CellGrid {
 public:
  // Cells per axis are capped so that (ix, iy, iz) pack into a 63-bit key;
  // above the cap the cell size grows, which stays correct (only slower).
  static constexpr std::int64_t kMaxCellsPerAxis = std::int64_t{1} << 20;

  // Bins `boxes` into cells of edge `min_cell_size` (or larger, see above).
  // Precondition: min_cell_size >= the width of every box on every axis.
  // Reuses its storage: no reallocation when the number of boxes is unchanged.
  void build(std::span<const Box> boxes, double min_cell_size);

  std::size_t num_cells() const { return cell_start_.empty() ? 0 : cell_start_.size() - 1; }
  double cell_size() const { return cell_size_; }
  // Cell of box `item` (0 .. num_cells()-1, ascending in (iz, iy, ix)).
  std::uint32_t cell_of(std::uint32_t item) const { return item_cell_[item]; }
  // Boxes in cell c, in ascending index order.
  std::span<const std::uint32_t> items_in(std::uint32_t c) const {
    return {sorted_items_.data() + cell_start_[c], sorted_items_.data() + cell_start_[c + 1]};
  }
  // Position range of cell c in sorted_items() (for callers keeping data in cell order).
  std::uint32_t begin_of(std::uint32_t c) const { return cell_start_[c]; }
  std::uint32_t end_of(std::uint32_t c) const { return cell_start_[c + 1]; }
  std::span<const std::uint32_t> sorted_items() const { return sorted_items_; }
  // Positions [begin, end) in sorted_items() of the boxes in the 27 cells
  // around cell c (itself included), as 9 rows along x; empty rows have
  // begin == end.
  struct Range {
    std::uint32_t begin = 0;
    std::uint32_t end = 0;
  };
  const std::array<Range, 9>& rows_of(std::uint32_t c) const { return cell_rows_[c]; }

 private:
  std::uint64_t pack(std::int64_t ix, std::int64_t iy, std::int64_t iz) const;
  std::uint32_t find_or_insert(std::uint64_t key);

  double cell_size_ = 0.0;
  std::vector<std::uint64_t> hash_keys_;   // open addressing, linear probing
  std::vector<std::uint32_t> hash_cells_;  // provisional cell id of each hash slot
  std::uint64_t hash_mask_ = 0;
  int hash_shift_ = 64;
  std::vector<std::uint64_t> cell_keys_;     // packed (ix, iy, iz) of each cell
  std::vector<std::uint32_t> item_cell_;     // cell of each box
  std::vector<std::uint32_t> cell_start_;    // CSR offsets into sorted_items_
  std::vector<std::uint32_t> sorted_items_;  // boxes grouped by cell
  std::vector<std::uint32_t> fill_;          // scratch for the counting sort
  std::vector<std::uint32_t> order_;         // scratch: cells sorted by key
  std::vector<std::uint64_t> keys_scratch_;  // scratch: keys in first-seen order
  std::vector<std::array<Range, 9>> cell_rows_;
};

}  // namespace fiberdem::neighbor
