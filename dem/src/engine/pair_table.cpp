#include "engine/pair_table.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fiberdem {

namespace {
bool slot_less(const PairSlot& s, const std::pair<std::uint32_t, std::uint32_t>& key) {
  return s.i < key.first || (s.i == key.first && s.j < key.second);
}
}  // namespace

PairTable::PairTable(const ElementTable& el, double skin) {
  double rmin = std::numeric_limits<double>::infinity();
  for (double r : el.radius) rmin = std::min(rmin, r);
  nopt_.skin = skin > 0.0 ? skin : 0.375 * (std::isfinite(rmin) ? rmin : 0.0);
}

void PairTable::restore(std::vector<PairSlot> slots) {
  pairs_ = std::move(slots);
  bounds_.clear();  // measure every pair once more
  force_rebuild_ = true;
  ++layout_;
}

void PairTable::restore_list(std::vector<Eigen::Vector3d> reference, std::size_t builds) {
  restored_reference_ = std::move(reference);
  restored_builds_ = builds;
}

void PairTable::update(const StepInput& in, const ElementTable& el, double scene_travel) {
  const auto x = std::span<const Eigen::Vector3d>(in.nodes.x);
  const int threads = in.threads;
  if (!restored_reference_.empty() && restored_reference_.size() == x.size()) {
    // The list of the uninterrupted run (restore_list), then its test.
    rebuild(restored_reference_, el, threads);
    list_.set_build_count(restored_builds_);
    force_rebuild_ = false;
    travel_at_build_ = std::numeric_limits<double>::quiet_NaN();
  }
  restored_reference_.clear();
  // Every node moved by at most scene_travel - travel_at_build_ since the
  // build, so the two largest displacements sum to at most twice that: below
  // the skin (with a relative allowance for the rounding of both tests) the
  // list's test would say no.
  const double moved = scene_travel - travel_at_build_;  // NaN: unknown
  const bool surely_fresh = moved >= 0.0 && 2.0 * moved * (1.0 + 1e-9) < nopt_.skin;
  const bool test = !force_rebuild_ && list_.builds() != 0 && !surely_fresh;
  if (test) ++rebuild_tests_;
  if (force_rebuild_ || list_.builds() == 0 || (test && list_.needs_rebuild(x))) {
    force_rebuild_ = false;
    rebuild(x, el, threads);
    travel_at_build_ = scene_travel;
  }
  if (bounds_.size() != pairs_.size()) {
    bounds_.resize(pairs_.size());
    for (std::size_t k = 0; k < pairs_.size(); ++k)
      bounds_[k] = PairBound{pairs_[k].i, pairs_[k].j};
  }
}

void PairTable::rebuild(std::span<const Eigen::Vector3d> x, const ElementTable& el, int threads) {
  {
    nopt_.threads = threads;
    list_.build(x, el.nelems, el.radius, nopt_);
    // Carry histories over by pair identity: both lists are sorted by (i, j).
    // Each thread merges a contiguous block of the new list, starting from a
    // binary search in the old one (the same slots for any thread count).
    const auto cand = list_.pairs();
    const auto nc = static_cast<std::int64_t>(cand.size());
    // The new list is written into the previous rebuild's old list (kept,
    // not freed): a fresh buffer of a large list (> 32 MB, glibc's largest
    // mmap threshold: ~210,000 candidates, ~7,000 paper fibers) came from
    // mmap at every rebuild, and its page faults cost 6 % of the 8,000-fiber
    // bed's step (docs/performance.md, "Cost against N"). Every slot is
    // assigned below, so the kept values never leak into the new list.
    // A buffer that must grow is allocated anew with 1/8 headroom (resize
    // alone would double it, and both buffers are kept).
    std::vector<PairSlot>& next = next_pairs_;
    std::vector<PairBound>& next_bounds = next_bounds_;
    const std::size_t want = cand.size() + cand.size() / 8;
    if (next.capacity() < cand.size()) {
      next = std::vector<PairSlot>();
      next.reserve(want);
    }
    if (next_bounds.capacity() < cand.size()) {
      next_bounds = std::vector<PairBound>();
      next_bounds.reserve(want);
    }
    next.resize(cand.size());
    next_bounds.resize(cand.size());
    const bool have_bounds = bounds_.size() == pairs_.size();
#pragma omp parallel num_threads(threads) if (nc > 2048 && threads > 1)
    {
      const auto nt = static_cast<std::int64_t>(omp_get_num_threads());
      const auto t = static_cast<std::int64_t>(omp_get_thread_num());
      const std::int64_t c0 = nc * t / nt, c1 = nc * (t + 1) / nt;
      auto o = c0 < nc ? static_cast<std::size_t>(
                             std::lower_bound(pairs_.begin(), pairs_.end(),
                                              std::pair{cand[static_cast<std::size_t>(c0)].first,
                                                        cand[static_cast<std::size_t>(c0)].second},
                                              slot_less) -
                             pairs_.begin())
                       : pairs_.size();
      for (std::int64_t c = c0; c < c1; ++c) {
        const auto [i, j] = cand[static_cast<std::size_t>(c)];
        while (o < pairs_.size() && slot_less(pairs_[o], {i, j})) ++o;
        PairSlot& s = next[static_cast<std::size_t>(c)];
        PairBound& b = next_bounds[static_cast<std::size_t>(c)];
        if (o < pairs_.size() && pairs_[o].i == i && pairs_[o].j == j) {
          s = pairs_[o];
          b = have_bounds ? bounds_[o] : PairBound{i, j};
        } else {
          s = PairSlot{};
          s.i = i;
          s.j = j;
          b = PairBound{i, j};
        }
      }
    }
    pairs_.swap(next);
    bounds_.swap(next_bounds);
    ++layout_;
  }
}

std::int64_t PairTable::find(std::uint32_t i, std::uint32_t j) const {
  if (i > j) std::swap(i, j);
  const auto it = std::lower_bound(pairs_.begin(), pairs_.end(), std::pair{i, j}, slot_less);
  if (it == pairs_.end() || it->i != i || it->j != j) return -1;
  return it - pairs_.begin();
}

}  // namespace fiberdem
