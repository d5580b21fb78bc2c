// The engine's active fiber-fiber contacts (Verlet candidates + geometry +
// joint rule) equal a brute-force evaluation over all element pairs, on a
// dense random scene, before and after many list rebuilds.
#include <algorithm>
#include <gtest/gtest.h>

#include <set>
#include <utility>

#include "fiberdem/runner.hpp"
#include "engine/contact_engine.hpp"
#include "engine_scenes.hpp"
#include "contact/contact.hpp"

namespace fiberdem {
namespace {

using PairKey = std::pair<std::uint32_t, std::uint32_t>;

struct ElemRef {
  std::uint32_t n0;
  int index, count;
  double radius;
};

std::vector<ElemRef> elements(const Simulation& sim) {
  std::vector<ElemRef> out;
  for (const auto& f : sim.fibers())
    for (std::uint32_t k = 0; k + 1 < f.nodes; ++k)
      out.push_back({f.first_node + k, static_cast<int>(k), static_cast<int>(f.nodes) - 1, f.radius});
  return out;
}

// All pairs i < j that do not share a node: element_contact + joint rule.
std::set<PairKey> brute_force(const Simulation& sim) {
  const auto el = elements(sim);
  const auto& x = sim.nodes().x;
  const auto seg = [&](std::size_t e) { return contact::Segment{x[el[e].n0], x[el[e].n0 + 1]}; };
  std::set<PairKey> out;
  for (std::size_t i = 0; i < el.size(); ++i) {
    for (std::size_t j = i + 1; j < el.size(); ++j) {
      const std::uint32_t a0 = el[i].n0, b0 = el[j].n0;
      if (a0 == b0 || a0 + 1 == b0 || b0 + 1 == a0) continue;  // shared node
      contact::Segment ap, an, bp, bn;
      contact::ChainElement ca, cb;
      const auto chain = [&](contact::ChainElement& c, std::size_t e, contact::Segment& p,
                             contact::Segment& n) {
        c.seg = seg(e);
        c.radius = el[e].radius;
        if (el[e].index > 0) { p = seg(e - 1); c.prev = &p; c.prev_has_prev = el[e].index > 1; }
        if (el[e].index + 1 < el[e].count) { n = seg(e + 1); c.next = &n; c.next_has_next = el[e].index + 2 < el[e].count; }
      };
      chain(ca, i, ap, an);
      chain(cb, j, bp, bn);
      if (contact::chain_contact(ca, cb))
        out.insert({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
    }
  }
  return out;
}

std::set<PairKey> engine_active(const Simulation& sim) {
  std::set<PairKey> out;
  for (const auto& p : sim.contacts()->pairs())
    if (p.active) out.insert({p.i, p.j});
  return out;
}

TEST(ActiveContacts, EqualBruteForceAllPairsThroughManyRebuilds) {
  const Scene scene = test::pour_scene(80, 11);
  Simulation sim(scene);
  auto* ce = sim.contacts();
  std::size_t checked = 0, max_contacts = 0;
  for (int k = 1; k <= 2400; ++k) {
    if (k % 7 == 0) ce->force_rebuild();
    sim.step();
    if (k % 100 != 0) continue;
    const auto expected = brute_force(sim);
    const auto got = engine_active(sim);
    EXPECT_EQ(got, expected) << "step " << k << ": engine " << got.size() << " contacts, brute force "
                             << expected.size();
    max_contacts = std::max(max_contacts, expected.size());
    ++checked;
  }
  EXPECT_GT(ce->rebuilds(), 300u);
  EXPECT_GT(max_contacts, 100u) << "scene not dense enough";
  EXPECT_EQ(checked, 24u);
}

// Issue 17: the time series reports contacts per element, counted here from
// the brute-force contact set (each fiber-fiber contact on two elements, a
// wall contact on one), and l_b / lambda = half of it.
TEST(ActiveContacts, TimeSeriesReportsContactsPerElement) {
  const Scene scene = test::pour_scene(60, 5);
  Simulation sim(scene);
  for (int k = 0; k < 1500; ++k) sim.step();
  const auto cols = timeseries_columns(sim);
  const auto vals = timeseries_values(sim);
  const auto col = [&](const std::string& name) {
    const auto it = std::find(cols.begin(), cols.end(), name);
    EXPECT_NE(it, cols.end()) << name;
    return it == cols.end() ? -1.0 : vals[static_cast<std::size_t>(it - cols.begin())];
  };
  const double elements = 60.0 * 3.0;
  const double ff = static_cast<double>(brute_force(sim).size());
  ASSERT_GT(ff, 20.0) << "scene not dense enough";
  const double per_element = (2.0 * ff + col("fw_contacts")) / elements;
  EXPECT_DOUBLE_EQ(col("contacts_per_element"), per_element);
  EXPECT_DOUBLE_EQ(col("lb_over_lambda"), 0.5 * per_element);
}

}  // namespace
}  // namespace fiberdem
