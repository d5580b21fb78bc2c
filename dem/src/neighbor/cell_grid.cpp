#include "neighbor/cell_grid.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <limits>

namespace fiberdem::neighbor {

namespace {
constexpr std::uint64_t kEmptyKey = ~std::uint64_t{0};  // bit 63 is never set by pack()
constexpr int kBitsPerAxis = 21;                        // 3 x 21 = 63 bits
constexpr std::uint64_t kAxisMask = (std::uint64_t{1} << kBitsPerAxis) - 1;
// Relative margin added to the cell size so that round-off in (lo - origin)/h
// cannot make two boxes whose lower corners differ by exactly one box width
// land two cells apart (the quotient is at most 2^20, its round-off ~1e-10).
constexpr double kCellMargin = 1e-6;
// Fibonacci hashing multiplier (2^64 / golden ratio).
constexpr std::uint64_t kHashMultiplier = 0x9E3779B97F4A7C15ULL;
}  // namespace

std::uint64_t CellGrid::pack(std::int64_t ix, std::int64_t iy, std::int64_t iz) const {
  return static_cast<std::uint64_t>(ix) | (static_cast<std::uint64_t>(iy) << kBitsPerAxis) |
         (static_cast<std::uint64_t>(iz) << (2 * kBitsPerAxis));
}

std::uint32_t CellGrid::find_or_insert(std::uint64_t key) {
  std::uint64_t h = (key * kHashMultiplier) >> hash_shift_;
  while (true) {
    const std::uint64_t k = hash_keys_[h];
    if (k == key) {
      return hash_cells_[h];
    }
    if (k == kEmptyKey) {
      const auto cell = static_cast<std::uint32_t>(cell_keys_.size());
      hash_keys_[h] = key;
      hash_cells_[h] = cell;
      cell_keys_.push_back(key);
      return cell;
    }
    h = (h + 1) & hash_mask_;
  }
}

void CellGrid::build(std::span<const Box> boxes, double min_cell_size) {
  const std::size_t n = boxes.size();
  assert(n < std::numeric_limits<std::uint32_t>::max());
  cell_keys_.clear();
  item_cell_.resize(n);
  sorted_items_.resize(n);
  if (n == 0) {
    cell_size_ = min_cell_size;
    cell_start_.assign(1, 0);
    cell_rows_.clear();
    return;
  }

  // Grid box from the data: only lower corners are binned, so their range
  // sets the number of cells per axis.
  Eigen::Vector3d origin = boxes[0].lo;
  Eigen::Vector3d top = boxes[0].lo;
  for (const Box& b : boxes) {
    origin = origin.cwiseMin(b.lo);
    top = top.cwiseMax(b.lo);
  }
  const double extent = (top - origin).maxCoeff();
  double h = min_cell_size * (1.0 + kCellMargin);
  h = std::max(h, extent / static_cast<double>(kMaxCellsPerAxis));
  if (!(h > 0.0)) {
    h = 1.0;  // all boxes are one point: any cell size works
  }
  cell_size_ = h;

  // Open-addressing table at most half full.
  const std::uint64_t capacity = std::max<std::uint64_t>(16, std::bit_ceil(2 * n));
  hash_mask_ = capacity - 1;
  hash_shift_ = 64 - std::countr_zero(capacity);
  hash_keys_.assign(capacity, kEmptyKey);
  hash_cells_.resize(capacity);

  // Cells get provisional ids in order of first appearance (by box index).
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d q = (boxes[i].lo - origin) / h;
    const auto ix = static_cast<std::int64_t>(std::floor(q.x()));
    const auto iy = static_cast<std::int64_t>(std::floor(q.y()));
    const auto iz = static_cast<std::int64_t>(std::floor(q.z()));
    item_cell_[i] = find_or_insert(pack(ix, iy, iz));
  }
  const std::size_t nc = cell_keys_.size();

  // Renumber cells by key so that x-neighbors are consecutive (keys are
  // unique, so the order is fully determined). The hash table keeps the
  // provisional ids; it is not used after this point.
  order_.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    order_[c] = static_cast<std::uint32_t>(c);
  }
  std::sort(order_.begin(), order_.end(),
            [this](std::uint32_t x, std::uint32_t y) { return cell_keys_[x] < cell_keys_[y]; });
  fill_.resize(nc);  // fill_ = rank of each provisional id
  keys_scratch_.assign(cell_keys_.begin(), cell_keys_.end());
  for (std::size_t r = 0; r < nc; ++r) {
    fill_[order_[r]] = static_cast<std::uint32_t>(r);
    cell_keys_[r] = keys_scratch_[order_[r]];
  }
  for (std::size_t i = 0; i < n; ++i) {
    item_cell_[i] = fill_[item_cell_[i]];
  }

  // Counting sort by cell; stable, so each cell lists its boxes ascending.
  cell_start_.assign(nc + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    ++cell_start_[item_cell_[i] + 1];
  }
  for (std::size_t c = 0; c < nc; ++c) {
    cell_start_[c + 1] += cell_start_[c];
  }
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    sorted_items_[fill_[item_cell_[i]]++] = static_cast<std::uint32_t>(i);
  }

  // Rows of the 27-cell stencil around each occupied cell: the occupied
  // cells among (ix-1..ix+1, iy+dy, iz+dz) have consecutive ids, so their
  // boxes are one range of sorted_items_. With cells in key order, the first
  // key of a row, key(max(ix-1, 0), iy+dy, iz+dz), never decreases from one
  // cell to the next, so each of the 9 rows is found by a pointer that only
  // moves forward through the sorted keys: O(cells), no hashing.
  cell_rows_.resize(nc);
  std::size_t k = 0;
  for (std::int64_t dz = -1; dz <= 1; ++dz) {
    for (std::int64_t dy = -1; dy <= 1; ++dy, ++k) {
      std::size_t p = 0;
      for (std::size_t c = 0; c < nc; ++c) {
        const std::uint64_t key = cell_keys_[c];
        const auto ix = static_cast<std::int64_t>(key & kAxisMask);
        const std::int64_t jy = static_cast<std::int64_t>((key >> kBitsPerAxis) & kAxisMask) + dy;
        const std::int64_t jz = static_cast<std::int64_t>(key >> (2 * kBitsPerAxis)) + dz;
        Range& row = cell_rows_[c][k];
        if (jy < 0 || jz < 0) {
          row = Range{};
          continue;
        }
        const std::uint64_t lo_key = pack(std::max<std::int64_t>(ix - 1, 0), jy, jz);
        const std::uint64_t hi_key = pack(ix + 1, jy, jz);
        while (p < nc && cell_keys_[p] < lo_key) {
          ++p;
        }
        std::size_t q = p;
        while (q < nc && cell_keys_[q] <= hi_key) {
          ++q;
        }
        row = Range{cell_start_[p], cell_start_[q]};
      }
    }
  }
}

}  // namespace fiberdem::neighbor
