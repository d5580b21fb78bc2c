// Parameters of the multi-contact beam (multi_contact_beam.hpp): the .prm
// declaration, parsing, validation, the CSV and summary.json output.
#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "fiberdem_fem/multi_contact_beam.hpp"
#include "prm_helpers.hpp"

namespace fiberdem::fem {

using namespace dealii;

double MultiContactBeamParameters::width() const { return 3 * std::numbers::pi * radius / 8; }

double MultiContactBeamParameters::second_moment_of_area() const {
  return std::numbers::pi * std::pow(radius, 4) / 4;
}

double three_point_bending_force(double span, double e, double nu, double second_moment,
                                 double shear_area, double travel) {
  const double g = e / (2 * (1 + nu));
  double compliance = std::pow(span, 3) / (48 * e * second_moment);
  if (shear_area > 0) compliance += span / (4 * g * shear_area);
  return travel / compliance;
}

namespace {
// The .prm entries (declared with their defaults and parsed by one list).
const auto entries = [](auto& v, MultiContactBeamParameters& p) {
  v.section("Geometry");
  v.entry("Radius", p.radius,
          "Fiber radius r [m]; the plane-stress beam has depth 2 r and width "
          "3 pi r / 8 (the circle's E I)");
  v.entry("Rod radius", p.rod_radius, "Radius of the three rigid rods [m]");
  v.entry("Span", p.span, "lambda, distance of the two support rods [m] (--span overrides)");
  v.entry("Length / span", p.length_over_span,
          "Fiber length L / lambda, free ends beyond the supports, >= 1.5");
  material_section(v, p.youngs_modulus, p.poisson_ratio);
  v.section("Mesh");
  v.entry("Cells through the depth", p.cells_through_depth,
          "Square cells across 2 r at --refine 0, even, 2-16");
  v.entry("Contact refinements", p.contact_refinements,
          "Graded levels around each contact point, 0-10");
  v.entry("Contact zone", p.contact_zone,
          "Candidate surface |x - x_c| <= zone r and outer graded radius [r]");
  v.entry("Inner radius", p.inner_radius, "Radius of the innermost graded disc [r]");
  v.entry("Polynomial degree", p.fe_degree, "Degree of the elements, 1-4 (Q1 locks in bending)");
  v.section("Load");
  v.entry("Travels", p.travels, "Indenter travel w / lambda, increasing, <= 0.05 (small strain)");
  v.section("Contact");
  v.entry("Maximum active-set iterations", p.max_active_set_iterations,
          "Primal-dual active-set iterations per LCP solve");
  v.section("Output");
  v.entry("Write VTU", p.write_vtu,
          "Displacement and contact forces for ParaView, one file per travel");
};

}  // namespace

std::string MultiContactBeamParameters::validate() const {
  if (!(radius > 0)) return broken_rule("Geometry/Radius", radius, "must be > 0");
  if (!(rod_radius > 0)) return broken_rule("Geometry/Rod radius", rod_radius, "must be > 0");
  if (!(span > 0)) return broken_rule("Geometry/Span", span, "must be > 0");
  // Two contact zones must not overlap: lambda / 2 > 2 zone r.
  if (!(span > 4 * contact_zone * radius))
    return broken_rule("Geometry/Span", span,
                       "must be > 4 Contact zone r (separate contact zones)");
  if (!(length_over_span >= 1.5 && length_over_span <= 20))
    return broken_rule("Geometry/Length / span", length_over_span, "must be in [1.5, 20]");
  if (!(youngs_modulus > 0))
    return broken_rule("Material/Young's modulus", youngs_modulus, "must be > 0");
  if (!(poisson_ratio > -1 && poisson_ratio < 0.5))
    return broken_rule("Material/Poisson's ratio", poisson_ratio, "must be in (-1, 0.5)");
  if (cells_through_depth < 2 || cells_through_depth > 16 || cells_through_depth % 2 != 0)
    return broken_rule("Mesh/Cells through the depth", cells_through_depth,
                       "must be even, in [2, 16]");
  if (contact_refinements > 10)
    return broken_rule("Mesh/Contact refinements", contact_refinements, "must be <= 10");
  if (!(contact_zone > 0 && contact_zone <= 1))
    return broken_rule("Mesh/Contact zone", contact_zone, "must be in (0, 1]");
  if (!(inner_radius > 0 && inner_radius < contact_zone))
    return broken_rule("Mesh/Inner radius", inner_radius, "must be in (0, Contact zone)");
  if (fe_degree < 1 || fe_degree > 4)
    return broken_rule("Mesh/Polynomial degree", fe_degree, "must be in [1, 4]");
  if (travels.empty()) return "Load/Travels: must not be empty";
  for (std::size_t i = 0; i < travels.size(); ++i) {
    if (!(travels[i] > 0 && travels[i] <= 0.05))
      return broken_rule("Load/Travels", travels[i], "must be in (0, 0.05] (small strain)");
    if (i > 0 && !(travels[i] > travels[i - 1]))
      return broken_rule("Load/Travels", travels[i], "must be increasing");
  }
  if (max_active_set_iterations < 1)
    return broken_rule("Contact/Maximum active-set iterations", max_active_set_iterations,
                       "must be >= 1");
  return "";
}

ParameterList MultiContactBeamParameters::as_list() const {
  const std::string tr = format_doubles(travels);
  return {{"radius", format_double(radius) + " m"},
          {"rod_radius", format_double(rod_radius) + " m"},
          {"span", format_double(span) + " m"},
          {"length_over_span", format_double(length_over_span) + " (fiber length " +
                                   format_double(length_over_span * span) + " m)"},
          {"width", format_double(width()) + " m (3 pi r / 8: b h^3 / 12 = pi r^4 / 4)"},
          {"second_moment_of_area", format_double(second_moment_of_area()) + " m^4"},
          {"youngs_modulus", format_double(youngs_modulus) + " Pa"},
          {"poisson_ratio", format_double(poisson_ratio)},
          {"cells_through_depth_refine0", std::to_string(cells_through_depth)},
          {"contact_refinements", std::to_string(contact_refinements)},
          {"contact_zone", format_double(contact_zone) + " r"},
          {"inner_radius", format_double(inner_radius) + " r"},
          {"fe_degree", std::to_string(fe_degree)},
          {"travels", tr + " (w / lambda)"},
          {"max_active_set_iterations", std::to_string(max_active_set_iterations)},
          {"friction", "none"},
          {"kinematics", "2D plane stress, small strain, gaps along y"},
          {"ends", "free (overhang (L - lambda) / 2 beyond each support)"},
          {"loading",
           "supports fixed, indenter lowered by w; the fiber floats (net force "
           "zero, rigid offset solved for), symmetric about mid-span"}};
}

MultiContactBeamParameters read_multi_contact_beam_parameters(const std::string& prm_file) {
  return read_parameters<MultiContactBeamParameters>(prm_file, entries);
}

std::string default_multi_contact_beam_prm() {
  return default_parameters_text<MultiContactBeamParameters>(entries);
}

std::string multi_contact_beam_stem(const MultiContactBeamParameters& params, unsigned refinement) {
  return "multi_contact_beam_lambda" + format_double(params.span * 1e3) + "_refine" +
         std::to_string(refinement);
}

CsvTable multi_contact_beam_table(const MultiContactBeamParameters& p,
                                  const MultiContactBeamResult& result) {
  CsvTable t;
  t.comments.push_back(
      "fiberdem-fem multi-contact-beam: fiber on two rigid support rods a span "
      "lambda apart, rigid indenter rod at mid-span, frictionless, 2D plane "
      "stress beam with the circular section's E I (multi_contact_beam.md)");
  add_run_comments(t, p.as_list(), result);
  t.comments.push_back(
      "travel_m = w, indenter travel (approach of the indenter and the supports); force_N = "
      "indenter force F (each support F/2); axis_deflection_m = deflection of the axis "
      "(mid-depth) at mid-span relative to the axis at the supports (the DEM's node line; no "
      "contact indentation in it); force_eb_N = 48 E I w / lambda^3; force_timoshenko_rect_N = "
      "w / (lambda^3/(48 E I) + lambda/(4 k G A)), A = b h, k = 5/6 (this model's section); "
      "force_timoshenko_circle_N: the same with A = pi r^2, k = 6 (1 + nu)/(7 + 6 nu) (the "
      "round fiber); indenter_half_width_m / support_half_width_m = extent of the loaded "
      "nodes; support_centre_offset_m = force-weighted x of the support patch - lambda/2; "
      "max_penetration_m = largest violation of the Signorini gaps");
  t.header = {"travel_m",
              "force_N",
              "axis_deflection_m",
              "force_eb_N",
              "force_timoshenko_rect_N",
              "force_timoshenko_circle_N",
              "indenter_half_width_m",
              "support_half_width_m",
              "support_centre_offset_m",
              "max_penetration_m"};
  const double e = p.youngs_modulus, nu = p.poisson_ratio, i = p.second_moment_of_area();
  const double a_rect = (5.0 / 6.0) * p.width() * 2 * p.radius;
  const double a_circ = 6 * (1 + nu) / (7 + 6 * nu) * std::numbers::pi * p.radius * p.radius;
  for (const auto& pt : result.points)
    t.rows.push_back({pt.travel, pt.force, pt.axis_deflection,
                      three_point_bending_force(p.span, e, nu, i, 0.0, pt.travel),
                      three_point_bending_force(p.span, e, nu, i, a_rect, pt.travel),
                      three_point_bending_force(p.span, e, nu, i, a_circ, pt.travel),
                      pt.indenter_half_width, pt.support_half_width, pt.support_centre,
                      pt.max_penetration});
  return t;
}

std::string multi_contact_beam_summary_json(const MultiContactBeamParameters& p,
                                            const MultiContactBeamResult& result) {
  const double a_rect = (5.0 / 6.0) * p.width() * 2 * p.radius;
  std::ostringstream s;
  open_summary_json(s, "multi-contact-beam", result);
  s << ",\n  \"span_m\": " << format_double(p.span);
  summary_json_mesh(s, result);
  s << ",\n  \"contact_candidates\": " << result.n_candidates
    << ",\n  \"min_cell_size_m\": " << format_double(result.min_cell_size)
    << ",\n  \"wall_time_s\": " << format_double(result.wall_time_s);
  open_summary_json_points(s);
  for (std::size_t k = 0; k < result.points.size(); ++k) {
    const auto& pt = result.points[k];
    const double ft = three_point_bending_force(p.span, p.youngs_modulus, p.poisson_ratio,
                                                p.second_moment_of_area(), a_rect, pt.travel);
    s << (k ? "," : "") << "\n    {\"travel_m\": " << format_double(pt.travel)
      << ", \"force_N\": " << format_double(pt.force)
      << ", \"axis_deflection_m\": " << format_double(pt.axis_deflection)
      << ", \"force_over_timoshenko_rect\": " << format_double(pt.force / ft)
      << ", \"lcp_solves\": " << pt.iterations << "}";
  }
  close_summary_json(s);
  return s.str();
}

}  // namespace fiberdem::fem
