#include "fiberdem/calibration/force_curve.hpp"

#include <cmath>

#include "fiberdem/calibration/table.hpp"

namespace fiberdem::calibration {
namespace {
std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace

std::string ContactMaterial::validate() const {
  if (!(radius > 0.0) || !std::isfinite(radius)) return "radius = " + num(radius) + ": must be > 0";
  if (!(youngs > 0.0) || !std::isfinite(youngs)) return "youngs = " + num(youngs) + ": must be > 0";
  if (!(poisson > -1.0 && poisson < 0.5))
    return "poisson = " + num(poisson) + ": must be in (-1, 0.5)";
  if (!(alpha > 0.0) || !std::isfinite(alpha)) return "alpha = " + num(alpha) + ": must be > 0";
  return {};
}

std::string validate_curve(const ForceCurve& c, std::size_t min_points) {
  const auto where = [&](std::size_t i) {
    return c.source + ":" + (i < c.lines.size() ? std::to_string(c.lines[i]) : std::string("?"));
  };
  if (c.law == CurveLaw::skewed_cylinders) {
    if (!(c.angle_rad >= 0.0 && c.angle_rad <= 0.5 * pi)) {
      return c.source + ": angle = " + num(c.angle_rad * 180.0 / pi) +
             " deg: must be the acute angle between the axes, in [0, 90]";
    }
    if (c.angle_rad < 0.1 * pi && !c.contact_length) {
      return c.source + ": angle = " + num(c.angle_rad * 180.0 / pi) +
             " deg is below 0.1 pi (18 deg), where Eq. 21 blends in F_n^max of Eq. 20, which "
             "needs the contact length L_c: give --contact-length";
    }
    if (c.contact_length && !(*c.contact_length > 0.0)) {
      return c.source + ": contact_length = " + num(*c.contact_length) + ": must be > 0";
    }
  }
  if (c.force_n.size() != c.size() || (c.weighted() && c.force_std_n.size() != c.size())) {
    return c.source + ": column lengths differ";
  }
  if (c.size() < min_points) {
    const std::string last = c.lines.empty() ? c.source : where(c.size() - 1);
    return last + ": only " + std::to_string(c.size()) + " data points; the fit has " +
           std::to_string(min_points - 1) + " parameter(s) and needs at least " +
           std::to_string(min_points) + " points (more points than parameters)";
  }
  bool any_force = false;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.overlap_m[i] < 0.0) {
      return where(i) + ": overlap_m = " + num(c.overlap_m[i]) +
             ": must be >= 0 (overlap > 0 is penetration)";
    }
    if (c.weighted() && !(c.force_std_n[i] > 0.0)) {
      return where(i) + ": force_std_N = " + num(c.force_std_n[i]) + ": must be > 0";
    }
    if (c.force_n[i] != 0.0) any_force = true;
  }
  // The contact force rises with the overlap (Eqs. 16-21): a curve whose
  // least-squares slope is <= 0 has its columns swapped, its sign flipped or
  // is not a loading curve.
  if (any_force && c.size() >= 2) {
    double mx = 0.0, my = 0.0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      mx += c.overlap_m[i];
      my += c.force_n[i];
    }
    mx /= static_cast<double>(c.size());
    my /= static_cast<double>(c.size());
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      sxy += (c.overlap_m[i] - mx) * (c.force_n[i] - my);
      sxx += (c.overlap_m[i] - mx) * (c.overlap_m[i] - mx);
    }
    if (sxx > 0.0 && !(sxy / sxx > 0.0))
      return where(0) + "-" + (c.lines.empty() ? "?" : std::to_string(c.lines.back())) +
             ": force_N falls with overlap_m (least-squares slope " + num(sxy / sxx) +
             " N/m): a contact force rises with the overlap; are the columns swapped or the sign flipped?";
  }
  if (!any_force) {
    return where(0) + "-" + (c.lines.empty() ? "?" : std::to_string(c.lines.back())) +
           ": all force_N values are zero: the curve carries no information on kappa";
  }
  return {};
}

ForceCurve truncate_curve(const ForceCurve& c, double max_overlap) {
  ForceCurve out = c;
  out.overlap_m.clear();
  out.force_n.clear();
  out.force_std_n.clear();
  out.lines.clear();
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.overlap_m[i] > max_overlap) continue;
    out.overlap_m.push_back(c.overlap_m[i]);
    out.force_n.push_back(c.force_n[i]);
    if (c.weighted()) out.force_std_n.push_back(c.force_std_n[i]);
    if (i < c.lines.size()) out.lines.push_back(c.lines[i]);
  }
  return out;
}

CurveResult load_force_curve(const std::string& path, CurveLaw law, double angle_rad,
                             std::optional<double> contact_length, std::size_t min_points) {
  CurveResult res;
  const auto t = read_table(path, {"overlap_m", "force_N"});
  if (!t.ok()) {
    res.error = t.error;
    return res;
  }
  ForceCurve& c = res.curve;
  c.source = path;
  c.law = law;
  c.angle_rad = angle_rad;
  c.contact_length = contact_length;
  c.overlap_m = t.table.column("overlap_m");
  c.force_n = t.table.column("force_N");
  if (t.table.column_index("force_std_N")) c.force_std_n = t.table.column("force_std_N");
  c.lines = t.table.row_lines;
  res.error = validate_curve(c, min_points);
  return res;
}

}  // namespace fiberdem::calibration
