#pragma once
// Verlet candidate list of fiber-element pairs (issue 4, section 1).
//
// A pair (i, j), i < j, is a candidate when the distance between the two
// element axes (segment-segment) is below r_i + r_j + skin and the elements
// share no node. Every point of an axis moves by at most the larger of its
// two nodes' displacements (it is a convex combination of them), and two
// candidates share no node, so the distance of any two axes shrinks since
// the build by at most d1 + d2, the two largest displacements of distinct
// nodes. While d1 + d2 <= skin, any two axes now closer than r_i + r_j were
// closer than r_i + r_j + skin at the build: every actual contact is in the
// list. needs_rebuild() tests exactly that condition (weaker than "no node
// moved more than skin/2", which it implies: one fast node alone no longer
// forces a rebuild; 9 % fewer rebuilds on the bench bed, results bitwise
// unchanged). It is conservative when d1 and d2 are nodes of one element.
// Radii and the element set are assumed fixed between builds.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "neighbor/cell_grid.hpp"

namespace fiberdem::neighbor {

struct Element {
  std::uint32_t node0, node1;  // node indices into positions
};

struct Options {
  double skin = 0.0;  // Verlet skin (m), >= 0
  // Builds with fewer elements run on one thread: below a few thousand
  // elements the OpenMP fork/join (and barrier waits on an oversubscribed
  // machine) cost more than they save. The output does not depend on it.
  std::size_t min_parallel_elements = 4096;
  // OpenMP threads for a build; 0 = the OpenMP default (omp_get_max_threads).
  int threads = 0;
  // Empty when valid, otherwise a message naming the key, value and rule.
  std::string validate() const;
};

using Pair = std::pair<std::uint32_t, std::uint32_t>;

// The candidate criterion itself: the axes [p0, p1] and [q0, q1] are closer
// than `cutoff` (= r_i + r_j + skin). Shared by build() and by brute-force
// references, so both decide boundary cases identically.
bool axes_within(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                 const Eigen::Vector3d& q1, double cutoff);

class VerletList {
 public:
  // Builds the cell grid over the element bounding boxes inflated by
  // radius + skin/2 and fills the candidate pairs, sorted by (i, j);
  // the output does not depend on the number of OpenMP threads.
  // Preconditions (asserted): radius.size() == elements.size(), node indices
  // < positions.size(), radius >= 0, opt.validate() empty.
  void build(std::span<const Eigen::Vector3d> positions, std::span<const Element> elements,
             std::span<const double> radius, const Options& opt);
  // Structure-of-arrays overload: node k is (x[k], y[k], z[k]).
  void build(std::span<const double> x, std::span<const double> y, std::span<const double> z,
             std::span<const Element> elements, std::span<const double> radius, const Options& opt);

  // True when the two largest node displacements since the last build sum to
  // more than the skin (or the node count changed, or there was no build yet).
  bool needs_rebuild(std::span<const Eigen::Vector3d> positions) const;
  bool needs_rebuild(std::span<const double> x, std::span<const double> y,
                     std::span<const double> z) const;

  std::span<const Pair> pairs() const { return pairs_; }
  std::size_t builds() const { return builds_; }
  // The node positions of the last build, and setting the build count: a
  // resumed run rebuilds the list at the positions of its last build before
  // the checkpoint, so it rebuilds at the same steps as an uninterrupted run.
  std::span<const Eigen::Vector3d> reference_positions() const { return ref_positions_; }
  void set_build_count(std::size_t n) { builds_ = n; }

  // Statistics of the last build.
  double cell_size() const { return grid_.cell_size(); }
  std::size_t num_cells() const { return grid_.num_cells(); }
  // Boxes scanned by the half-shell search (each box pair at most once).
  std::size_t box_tests() const { return box_tests_; }
  // Pairs that passed the box test and were given to the segment distance.
  std::size_t distance_tests() const { return distance_tests_; }

 private:
  // The steps of a build, in order: element boxes (returns the largest
  // width, the cell size), boxes and segments in cell order, the half-shell
  // search (per thread; returns the threads used), the pairs in canonical order.
  void build_impl(std::span<const Element> elements, std::span<const double> radius,
                  const Options& opt);
  double inflate_boxes(std::span<const Element> elements, std::span<const double> radius,
                       const Options& opt, int team);
  void sort_by_cell(std::span<const Element> elements, std::span<const double> radius);
  std::size_t search_pairs(std::size_t n, const Options& opt, int team);
  void search_range(std::size_t begin, std::size_t end, std::size_t t, double skin);
  void merge_pairs(std::size_t n, std::size_t used_threads, const Options& opt, int team);

  std::vector<Eigen::Vector3d> ref_positions_;  // node positions at the last build
  double skin_ = 0.0;
  std::size_t builds_ = 0;
  std::size_t distance_tests_ = 0;
  std::size_t box_tests_ = 0;
  CellGrid grid_;
  std::vector<Box> boxes_;
  // Box corners and element ids in cell order (structure of arrays), so the
  // inner loop reads memory sequentially.
  std::array<std::vector<double>, 6> sorted_bounds_;  // lo x, y, z, hi x, y, z
  // Axis end points, radius and node ids in cell order: the exact test reads
  // them next to the box instead of through node indices.
  struct SortedSegment {
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
    Eigen::Vector3d p1 = Eigen::Vector3d::Zero();
    double radius = 0.0;
    std::uint32_t element = 0;
    std::uint32_t node0 = 0;
    std::uint32_t node1 = 0;
  };
  std::vector<SortedSegment> sorted_segments_;
  std::vector<std::vector<Pair>> thread_pairs_;
  std::vector<std::vector<std::uint32_t>> thread_candidates_;
  std::vector<std::size_t> pair_start_;  // counting sort of the pairs by i
  std::vector<std::size_t> pair_fill_;
  std::vector<std::size_t> thread_tests_;
  std::vector<std::size_t> thread_box_tests_;
  std::vector<Pair> pairs_;
};

}  // namespace fiberdem::neighbor
