// libFuzzer target: the calibration CSV reader (calibration/src/table.cpp)
// and the force-curve rules (calibration/src/force_curve.cpp). Errors are a
// status with a message, never an exception: any exception, crash or
// sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fiberdem/calibration/force_curve.hpp"
#include "fiberdem/calibration/table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fc = fiberdem::calibration;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto r = fc::parse_table(text, "fuzz.csv", {"overlap_m", "force_N"});
  if (!r.ok()) return 0;
  (void)r.table.find_meta("angle");
  fc::ForceCurve c;
  c.source = "fuzz.csv";
  c.law = fc::CurveLaw::skewed_cylinders;
  c.angle_rad = 0.5;
  c.overlap_m = r.table.column("overlap_m");
  c.force_n = r.table.column("force_N");
  if (r.table.column_index("force_std_N")) c.force_std_n = r.table.column("force_std_N");
  c.lines = r.table.row_lines;
  (void)fc::validate_curve(c, 2);
  (void)fc::truncate_curve(c, 1e-3);
  return 0;
}
