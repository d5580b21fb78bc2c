#pragma once
#include <cstdint>
#include <vector>

#include "fiberdem/model/scene.hpp"

namespace fiberdem {

// Place spec.count straight fibers with random orientation (tilt from the
// horizontal up to max_tilt_deg, uniform azimuth) inside the cylinder, in
// batches of spec.batch stacked upwards so that the column has solid
// fraction ~column_fraction, none closer than `gap` to another or to the
// wall. Deterministic for a seed. Throws std::runtime_error if a fiber
// cannot be placed after many attempts.
std::vector<FiberSpec> place_fibers(const PackingSpec& spec, std::uint64_t seed);

struct BedMeasure {
  double height = 0.0;          // bed top above the bottom (m): 98th percentile node height + r
  double solid_fraction = 0.0;  // fiber volume / (pi R^2 height)
  double aspect_ratio = 0.0;    // L / (2 r)
};
BedMeasure measure_bed(const std::vector<Eigen::Vector3d>& nodes, const PackingSpec& spec);

}  // namespace fiberdem
