#include "neighbor/verlet_list.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "neighbor/segment_distance.hpp"

namespace fiberdem::neighbor {

namespace {
// Extra box inflation so the box prefilter stays conservative under
// round-off: relative to the inflation (radius + skin/2) and to the size of
// the coordinates (a few ulps of |x|). Both are far below any physical length.
constexpr double kPadRelative = 1e-9;
constexpr double kPadCoordinate = 1e-13;

int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}
}  // namespace

std::string Options::validate() const {
  if (!std::isfinite(skin) || skin < 0.0) {
    std::ostringstream msg;
    msg << "neighbor.skin = " << skin << ": must be finite and >= 0";
    return msg.str();
  }
  if (threads < 0) {
    std::ostringstream msg;
    msg << "neighbor.threads = " << threads << ": must be >= 0 (0 = OpenMP default)";
    return msg.str();
  }
  return {};
}

bool axes_within(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                 const Eigen::Vector3d& q1, double cutoff) {
  return segment_distance_squared(p0, p1, q0, q1) < cutoff * cutoff;
}

void VerletList::build(std::span<const Eigen::Vector3d> positions,
                       std::span<const Element> elements, std::span<const double> radius,
                       const Options& opt) {
  ref_positions_.assign(positions.begin(), positions.end());
  build_impl(elements, radius, opt);
}

void VerletList::build(std::span<const double> x, std::span<const double> y,
                       std::span<const double> z, std::span<const Element> elements,
                       std::span<const double> radius, const Options& opt) {
  assert(x.size() == y.size() && x.size() == z.size());
  ref_positions_.resize(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    ref_positions_[k] = Eigen::Vector3d(x[k], y[k], z[k]);
  }
  build_impl(elements, radius, opt);
}

void VerletList::build_impl(std::span<const Element> elements, std::span<const double> radius,
                            const Options& opt) {
  assert(opt.validate().empty());
  assert(radius.size() == elements.size());
  skin_ = opt.skin;
  ++builds_;
  const int team = opt.threads > 0 ? opt.threads : max_threads();
  const double max_width = inflate_boxes(elements, radius, opt, team);
  // Cell size = the largest inflated box width (see cell_grid.hpp): then the
  // 27 cells around a box's lower corner hold every box that can overlap it.
  grid_.build(boxes_, max_width);
  sort_by_cell(elements, radius);
  const std::size_t used_threads = search_pairs(elements.size(), opt, team);
  merge_pairs(elements.size(), used_threads, opt, team);
}

double VerletList::inflate_boxes(std::span<const Element> elements, std::span<const double> radius,
                                 const Options& opt, int team) {
  const std::span<const Eigen::Vector3d> pos(ref_positions_);
  const std::size_t n = elements.size();
  const auto n_signed = static_cast<std::int64_t>(n);
  const double half_skin = 0.5 * opt.skin;
  // Element boxes inflated by r + skin/2: if two axes are closer than
  // r_i + r_j + skin, their inflated boxes overlap on every axis.
  boxes_.resize(n);
  double max_width = 0.0;
#pragma omp parallel for schedule(static) reduction(max          \
                                                    : max_width) \
    num_threads(team) if (n >= opt.min_parallel_elements)
  for (std::int64_t ii = 0; ii < n_signed; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const Element& e = elements[i];
    assert(e.node0 < pos.size() && e.node1 < pos.size());
    assert(radius[i] >= 0.0);
    const Eigen::Vector3d& a = pos[e.node0];
    const Eigen::Vector3d& b = pos[e.node1];
    assert(a.allFinite() && b.allFinite());
    const double inflate = radius[i] + half_skin;
    const double scale = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
    const double grow = inflate * (1.0 + kPadRelative) + kPadCoordinate * scale;
    boxes_[i].lo = a.cwiseMin(b).array() - grow;
    boxes_[i].hi = a.cwiseMax(b).array() + grow;
    max_width = std::max(max_width, (boxes_[i].hi - boxes_[i].lo).maxCoeff());
  }
  return max_width;
}

void VerletList::sort_by_cell(std::span<const Element> elements, std::span<const double> radius) {
  const std::span<const Eigen::Vector3d> pos(ref_positions_);
  const std::size_t n = elements.size();
  const auto sorted = grid_.sorted_items();
  for (auto& v : sorted_bounds_) {
    v.resize(n);
  }
  sorted_segments_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t e = sorted[k];
    const Box& b = boxes_[e];
    for (Eigen::Index d = 0; d < 3; ++d) {
      const auto du = static_cast<std::size_t>(d);
      sorted_bounds_[du][k] = b.lo[d];
      sorted_bounds_[du + 3][k] = b.hi[d];
    }
    const Element& el = elements[e];
    sorted_segments_[k] =
        SortedSegment{pos[el.node0], pos[el.node1], radius[e], e, el.node0, el.node1};
  }
}

// Pair search in cell order over a half shell: from the box at sorted
// position k, scan the rest of its own row (positions > k: its own cell
// after k and the cell at x+1) and the four rows ahead of it ((dy, dz) =
// (+1, 0) and (*, +1)). Every pair of boxes in neighboring cells is then
// visited exactly once, and memory is read in cell order. Each thread takes
// a contiguous range of positions and keeps its own buffer.
std::size_t VerletList::search_pairs(std::size_t n, const Options& opt, int team) {
  const auto slots = static_cast<std::size_t>(team);
  if (thread_pairs_.size() < slots) {
    thread_pairs_.resize(slots);
    thread_candidates_.resize(slots);
  }
  thread_tests_.assign(slots, 0);
  thread_box_tests_.assign(slots, 0);
  std::size_t used_threads = 1;
#pragma omp parallel num_threads(team) if (n >= opt.min_parallel_elements)
  {
#ifdef _OPENMP
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
#else
    const std::size_t nt = 1;
    const std::size_t t = 0;
#endif
    if (t == 0) {
      used_threads = nt;
    }
    search_range(n * t / nt, n * (t + 1) / nt, t, opt.skin);
  }
  return used_threads;
}

void VerletList::search_range(std::size_t begin, std::size_t end, std::size_t t, double skin) {
  std::vector<Pair>& out = thread_pairs_[t];
  std::vector<std::uint32_t>& cand = thread_candidates_[t];
  out.clear();
  std::size_t tests = 0;
  std::size_t box_tests = 0;
  const double* lx = sorted_bounds_[0].data();
  const double* ly = sorted_bounds_[1].data();
  const double* lz = sorted_bounds_[2].data();
  const double* hx = sorted_bounds_[3].data();
  const double* hy = sorted_bounds_[4].data();
  const double* hz = sorted_bounds_[5].data();
  const SortedSegment* seg = sorted_segments_.data();
  for (std::size_t k = begin; k < end; ++k) {
    const double ilx = lx[k], ily = ly[k], ilz = lz[k];
    const double ihx = hx[k], ihy = hy[k], ihz = hz[k];
    const SortedSegment& sa = seg[k];
    const auto& rows = grid_.rows_of(grid_.cell_of(sa.element));
    // Rows are indexed (dz + 1) * 3 + (dy + 1); 4 is the box's own row.
    const std::array<CellGrid::Range, 5> shell = {
        CellGrid::Range{static_cast<std::uint32_t>(k + 1), rows[4].end}, rows[5], rows[6], rows[7],
        rows[8]};
    // Box prefilter without data-dependent branches: every box of the
    // shell is tested, survivors are compacted into `cand`.
    std::size_t count = 0;
    for (const CellGrid::Range& row : shell) {
      if (row.end <= row.begin) {
        continue;
      }
      box_tests += row.end - row.begin;
      if (cand.size() < count + (row.end - row.begin)) {
        cand.resize(2 * (count + (row.end - row.begin)));
      }
      std::uint32_t* c = cand.data();
      for (std::uint32_t q = row.begin; q < row.end; ++q) {
        const bool keep = (lx[q] <= ihx) & (hx[q] >= ilx) & (ly[q] <= ihy) & (hy[q] >= ily) &
                          (lz[q] <= ihz) & (hz[q] >= ilz);
        c[count] = q;
        count += keep ? 1U : 0U;
      }
    }
    for (std::size_t q = 0; q < count; ++q) {
      const SortedSegment& sb = seg[cand[q]];
      const bool a_first = sa.element < sb.element;
      const SortedSegment& si = a_first ? sa : sb;  // the lower element index
      const SortedSegment& sj = a_first ? sb : sa;
      if (si.node0 == sj.node0 || si.node0 == sj.node1 || si.node1 == sj.node0 ||
          si.node1 == sj.node1) {
        continue;  // elements sharing a node never contact each other
      }
      ++tests;
      // Evaluated in (i, j) order so that any other evaluation of the
      // criterion on (i, j) gives the same bits.
      if (axes_within(si.p0, si.p1, sj.p0, sj.p1, si.radius + sj.radius + skin)) {
        out.emplace_back(si.element, sj.element);
      }
    }
  }
  thread_tests_[t] = tests;
  thread_box_tests_[t] = box_tests;
}

// Canonical order: counting sort by i, then each i's few partners by j.
// The result is the sorted set, whatever the thread ranges were.
void VerletList::merge_pairs(std::size_t n, std::size_t used_threads, const Options& opt,
                             int team) {
  const auto n_signed = static_cast<std::int64_t>(n);
  pair_start_.assign(n + 1, 0);
  distance_tests_ = 0;
  box_tests_ = 0;
  std::size_t total = 0;
  for (std::size_t t = 0; t < used_threads; ++t) {
    for (const Pair& pr : thread_pairs_[t]) {
      ++pair_start_[pr.first + 1];
    }
    total += thread_pairs_[t].size();
    distance_tests_ += thread_tests_[t];
    box_tests_ += thread_box_tests_[t];
  }
  for (std::size_t i = 0; i < n; ++i) {
    pair_start_[i + 1] += pair_start_[i];
  }
  pairs_.resize(total);
  pair_fill_.assign(pair_start_.begin(), pair_start_.end() - 1);
  for (std::size_t t = 0; t < used_threads; ++t) {
    for (const Pair& pr : thread_pairs_[t]) {
      pairs_[pair_fill_[pr.first]++] = pr;
    }
  }
#pragma omp parallel for schedule(static) num_threads(team) if (n >= opt.min_parallel_elements)
  for (std::int64_t ii = 0; ii < n_signed; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const auto first = static_cast<std::ptrdiff_t>(pair_start_[i]);
    const auto last = static_cast<std::ptrdiff_t>(pair_start_[i + 1]);
    if (last - first > 1) {
      std::sort(pairs_.begin() + first, pairs_.begin() + last);
    }
  }
}

namespace {
// The two largest squared displacements, d1 >= d2, of distinct nodes.
struct TopTwo {
  double d1 = 0.0, d2 = 0.0;
  void add(double d) {
    if (d > d2) {
      if (d > d1) {
        d2 = d1;
        d1 = d;
      } else {
        d2 = d;
      }
    }
  }
  // d1 + d2 > skin, compared without square roots while it is clear-cut.
  bool exceeds(double skin) const {
    if (d1 > skin * skin) return true;  // d1 alone is beyond the skin
    return std::sqrt(d1) + std::sqrt(d2) > skin;
  }
};
}  // namespace

bool VerletList::needs_rebuild(std::span<const Eigen::Vector3d> positions) const {
  if (builds_ == 0 || positions.size() != ref_positions_.size()) {
    return true;
  }
  TopTwo top;
  for (std::size_t k = 0; k < positions.size(); ++k) {
    top.add((positions[k] - ref_positions_[k]).squaredNorm());
  }
  return top.exceeds(skin_);
}

bool VerletList::needs_rebuild(std::span<const double> x, std::span<const double> y,
                               std::span<const double> z) const {
  assert(x.size() == y.size() && x.size() == z.size());
  if (builds_ == 0 || x.size() != ref_positions_.size()) {
    return true;
  }
  TopTwo top;
  for (std::size_t k = 0; k < x.size(); ++k) {
    top.add((Eigen::Vector3d(x[k], y[k], z[k]) - ref_positions_[k]).squaredNorm());
  }
  return top.exceeds(skin_);
}

}  // namespace fiberdem::neighbor
