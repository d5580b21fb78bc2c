#include "fiberdem_fem/crossed_cylinders.hpp"

#include <cmath>
namespace fiberdem::fem {
double hertz_crossed_cylinders(double r, double e, double nu, double delta) {
  return 2.0 / 3.0 * e / (1 - nu * nu) * std::sqrt(r) * std::pow(delta, 1.5);
}
}  // namespace fiberdem::fem
namespace fiberdem::fem {
std::string CrossedCylindersParameters::validate() const { return {}; }
CrossedCylindersParameters read_crossed_cylinders_parameters(const std::string&) { return {}; }
std::string default_crossed_cylinders_prm() { return {}; }
CrossedCylindersResult run_crossed_cylinders(const CrossedCylindersParameters&, unsigned,
                                             const std::string&) {
  return {};
}
CsvTable crossed_cylinders_table(const CrossedCylindersParameters&, const CrossedCylindersResult&) {
  return {};
}
std::string crossed_cylinders_summary_json(const CrossedCylindersParameters&,
                                           const CrossedCylindersResult&) {
  return {};
}
}  // namespace fiberdem::fem
