#pragma once
// Random fiber scenes for the neighbor tests and benchmark: chains of
// elements (consecutive node pairs) with random orientation, optionally
// curled so that fibers fold back onto themselves.
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "neighbor/segment_distance.hpp"
#include "neighbor/verlet_list.hpp"

namespace fiberdem::neighbor::testing {

struct FiberScene {
  std::vector<Eigen::Vector3d> nodes;
  std::vector<Element> elements;
  std::vector<double> radius;
};

inline Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  while (true) {
    const Eigen::Vector3d v(g(rng), g(rng), g(rng));
    const double n = v.norm();
    if (n > 1e-6) {
      return v / n;
    }
  }
}

// Appends one fiber of n_nodes nodes from `start`; each element direction is
// the previous one plus `curl` times a random unit vector (curl = 0: straight,
// curl >~ 1: tightly folded).
inline void add_fiber(FiberScene& s, const Eigen::Vector3d& start, int n_nodes, double lb, double r,
                      double curl, std::mt19937_64& rng) {
  Eigen::Vector3d p = start;
  Eigen::Vector3d dir = random_unit(rng);
  s.nodes.push_back(p);
  for (int k = 1; k < n_nodes; ++k) {
    if (k > 1 && curl > 0.0) {
      dir = (dir + curl * random_unit(rng)).normalized();
    }
    p += lb * dir;
    s.nodes.push_back(p);
    const auto n1 = static_cast<std::uint32_t>(s.nodes.size() - 1);
    s.elements.push_back({n1 - 1, n1});
    s.radius.push_back(r);
  }
}

// A hairpin: n_half elements along +x, one element across (length `gap`),
// n_half elements back along -x at distance `gap`: the two legs are
// non-adjacent elements of one fiber lying side by side.
inline void add_hairpin(FiberScene& s, const Eigen::Vector3d& start, int n_half, double lb,
                        double gap, double r) {
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k <= n_half; ++k) {
    pts.push_back(start + Eigen::Vector3d(lb * k, 0.0, 0.0));
  }
  for (int k = n_half; k >= 0; --k) {
    pts.push_back(start + Eigen::Vector3d(lb * k, gap, 0.0));
  }
  for (std::size_t k = 0; k < pts.size(); ++k) {
    s.nodes.push_back(pts[k]);
    if (k > 0) {
      const auto n1 = static_cast<std::uint32_t>(s.nodes.size() - 1);
      s.elements.push_back({n1 - 1, n1});
      s.radius.push_back(r);
    }
  }
}

// n_fibers fibers with starts uniform in [0, box]^3 (fibers may leave the box).
inline FiberScene random_scene(int n_fibers, int n_nodes, double lb, double r, double box,
                               double curl, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, box);
  FiberScene s;
  for (int f = 0; f < n_fibers; ++f) {
    const Eigen::Vector3d start(u(rng), u(rng), u(rng));
    add_fiber(s, start, n_nodes, lb, r, curl, rng);
  }
  return s;
}

// All-pairs reference with the same criterion as VerletList::build.
inline std::vector<Pair> brute_force_pairs(const FiberScene& s, double skin) {
  std::vector<Pair> out;
  const auto n = static_cast<std::uint32_t>(s.elements.size());
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t j = i + 1; j < n; ++j) {
      const Element& a = s.elements[i];
      const Element& b = s.elements[j];
      if (a.node0 == b.node0 || a.node0 == b.node1 || a.node1 == b.node0 || a.node1 == b.node1) {
        continue;
      }
      if (axes_within(s.nodes[a.node0], s.nodes[a.node1], s.nodes[b.node0], s.nodes[b.node1],
                      s.radius[i] + s.radius[j] + skin)) {
        out.emplace_back(i, j);
      }
    }
  }
  return out;
}

}  // namespace fiberdem::neighbor::testing
