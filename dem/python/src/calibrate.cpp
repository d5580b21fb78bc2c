// fiberdem.calibrate: the Ceres fits of `fiberdem calibrate kappa|damping`
// on arrays, returning the CLI's result.json object (docs/calibration.md).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "fiberdem/calibration/damping_fit.hpp"
#include "fiberdem/calibration/force_curve.hpp"
#include "fiberdem/calibration/kappa_fit.hpp"
#include "fiberdem/calibration/report.hpp"

namespace py = pybind11;

namespace fiberdem::python {
namespace {

using namespace fiberdem::calibration;

void require(bool ok, const std::string& what) {
  if (!ok) throw py::value_error(what);
}

// A fit without the GIL; a failure becomes ValueError (the data or options
// are at fault, the CLI's exit 2) or RuntimeError (the solver).
template <class Fit>
auto run_fit(const char* what, const Fit& fit) {
  decltype(fit()) r;
  {
    py::gil_scoped_release release;
    r = fit();
  }
  if (!r.success) {
    if (r.bad_input) throw py::value_error(r.message);
    throw std::runtime_error(std::string(what) + " fit failed: " + r.message);
  }
  return r;
}

std::vector<int> line_numbers(std::size_t n) {
  std::vector<int> lines(n);
  for (std::size_t i = 0; i < n; ++i) lines[i] = static_cast<int>(i) + 1;  // array index + 1
  return lines;
}

std::string kappa(const std::vector<double>& overlap, const std::vector<double>& force,
                  double radius, double youngs, double poisson, double angle_deg,
                  const std::optional<std::vector<double>>& force_std,
                  std::optional<double> contact_length, bool fit_modulus, const std::string& loss,
                  double alpha) {
  require(overlap.size() == force.size(), "overlap and force: must have the same length (" +
                                              std::to_string(overlap.size()) + " vs " +
                                              std::to_string(force.size()) + ")");
  require(std::isfinite(angle_deg) && angle_deg > 0.0 && angle_deg <= 90.0,
          "angle = " + std::to_string(angle_deg) + ": must lie in (0, 90] degrees");
  ForceCurve c;
  c.source = "<array>";
  c.law = CurveLaw::skewed_cylinders;
  c.angle_rad = angle_deg * pi / 180.0;
  c.contact_length = contact_length;
  c.overlap_m = overlap;
  c.force_n = force;
  if (force_std) {
    require(force_std->size() == force.size(), "force_std: must have the length of force");
    c.force_std_n = *force_std;
  }
  c.lines = line_numbers(overlap.size());
  const std::string bad_curve = validate_curve(c, 3);
  require(bad_curve.empty(), bad_curve);
  KappaFitOptions o;
  o.material.radius = radius;
  o.material.youngs = youngs;
  o.material.poisson = poisson;
  o.material.alpha = alpha;
  o.fit_modulus = fit_modulus;
  const auto lk = loss_from_string(loss);
  require(lk.has_value(), "loss = \"" + loss + "\": must be none, huber or cauchy");
  o.loss = *lk;
  const std::string bad = o.validate();
  require(bad.empty(), bad);
  const std::vector<ForceCurve> curves{c};
  const KappaFitResult r = run_fit("kappa", [&] { return fit_kappa(curves, o); });
  return kappa_result_json(curves, o, r, "python: fiberdem.calibrate.kappa");
}

std::string damping(const std::vector<double>& speed, const std::vector<double>& restitution,
                    const std::optional<std::vector<double>>& restitution_std, double radius,
                    double length, double density, int nodes, double youngs, double poisson,
                    double dt) {
  require(speed.size() == restitution.size(),
          "impact_speed and restitution: must have the same length");
  RestitutionData d;
  d.source = "<array>";
  d.impact_speed_m_s = speed;
  d.restitution = restitution;
  if (restitution_std) {
    require(restitution_std->size() == restitution.size(),
            "restitution_std: must have the length of restitution");
    d.restitution_std = *restitution_std;
  }
  d.lines = line_numbers(speed.size());
  const std::string bad_data = validate_restitution(d, 2);
  require(bad_data.empty(), bad_data);
  DampingFitOptions o;
  o.model.radius = radius;
  o.model.length = length;
  o.model.density = density;
  o.model.nodes = nodes;
  o.model.youngs = youngs;
  o.model.poisson = poisson;
  o.model.dt = dt;
  const std::string bad = o.validate();
  require(bad.empty(), bad);
  const DampingFitResult r = run_fit("damping", [&] { return fit_beta_c(d, o); });
  return damping_result_json(d, o, r, "python: fiberdem.calibrate.damping");
}

}  // namespace

void bind_calibration(py::module_& m) {
  m.def("_calibrate_kappa", &kappa, py::arg("overlap"), py::arg("force"), py::arg("radius"),
        py::arg("youngs"), py::arg("poisson"), py::arg("angle"), py::arg("force_std") = std::nullopt,
        py::arg("contact_length") = std::nullopt, py::arg("fit_modulus") = false,
        py::arg("loss") = "none", py::arg("alpha") = 0.974,
        "`fiberdem calibrate kappa` on arrays (SI units): the result.json dict (use "
        "fiberdem.calibrate.kappa).");
  m.def("_calibrate_damping", &damping, py::arg("impact_speed"), py::arg("restitution"),
        py::arg("restitution_std") = std::nullopt, py::arg("radius") = 1.2e-3,
        py::arg("length") = 60e-3, py::arg("density") = 1157.5, py::arg("nodes") = 11,
        py::arg("youngs") = 6.35e6, py::arg("poisson") = 0.3, py::arg("dt") = 6e-6,
        "`fiberdem calibrate damping` on arrays: the result.json dict (use "
        "fiberdem.calibrate.damping).");
}

}  // namespace fiberdem::python
