#include "engine/elements.hpp"

#include <cmath>
#include <numbers>

#include "fiberdem/simulation.hpp"

namespace fiberdem {

ElementTable::ElementTable(const Scene& scene, const std::vector<FiberRange>& fibers) {
  for (std::size_t f = 0; f < fibers.size(); ++f) {
    const auto& r = fibers[f];
    const auto& spec = scene.fibers[f];
    const double mass = scene.materials[static_cast<std::size_t>(r.material)].density *
                        fiberdem::fiber_volume(spec.length, spec.radius);
    fiber_volume += fiberdem::fiber_volume(spec.length, spec.radius);
    fiber_length.push_back(spec.length);
    const int count = static_cast<int>(r.nodes) - 1;
    fiber_first.push_back(static_cast<std::uint32_t>(elems.size()));
    for (int k = 0; k < count; ++k) {
      ContactElement e;
      e.n0 = r.first_node + static_cast<std::uint32_t>(k);
      e.n1 = e.n0 + 1;
      e.fiber = static_cast<int>(f);
      e.index = k;
      e.count = count;
      e.radius = r.radius;
      e.mass = mass / count;  // element mass (docs/model.md)
      e.material = r.material;
      e.rest_length = r.rest_length;
      {
        const Material& mat = scene.materials[static_cast<std::size_t>(r.material)];
        e.line_density = mat.density * std::numbers::pi * r.radius * r.radius;
        e.damping_length = mat.damping_length;
        const double i_area = 0.25 * std::numbers::pi * std::pow(r.radius, 4);
        e.bend_flex = r.rest_length / (mat.bond_youngs * i_area);  // 1 / K_bend, Eq. 6
        e.ei = mat.bond_youngs * i_area;
        e.ga = mat.shear_coefficient * mat.bond_youngs / (2.0 * (1.0 + mat.poisson)) *
               std::numbers::pi * r.radius * r.radius;  // Eq. 4: K_t l_b
      }
      elems.push_back(e);
      nelems.push_back({e.n0, e.n1});
      // Curved elements reach past their chord's cylinder by the arc's
      // offset: the candidate search covers bends up to 0.5 rad per element
      // (offset l / 16; FiberPairContacts counts larger ones).
      radius.push_back(scene.contact.curved_elements ? e.radius + r.rest_length / 16.0 : e.radius);
    }
  }
  fiber_first.push_back(static_cast<std::uint32_t>(elems.size()));
}

}  // namespace fiberdem
