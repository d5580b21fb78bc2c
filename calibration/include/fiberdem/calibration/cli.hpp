#pragma once
// `fiberdem calibrate ...`: the command-line front end of the calibration.
//   fiberdem calibrate kappa   --data F.csv --radius R --youngs E --poisson NU [...]
//   fiberdem calibrate damping --data F.csv [--radius --length --density --nodes ...]
//   fiberdem calibrate bond-damping --data F.csv [...]   (beta_b, runs the simulator)
//   fiberdem calibrate synth kappa|damping|bond-damping ... --out F.csv   (SYNTHETIC data)
// `fiberdem calibrate --help` lists every option.
#include <string>
#include <vector>

namespace fiberdem::calibration {

// args: everything after "fiberdem calibrate", e.g. {"kappa", "--data", "f.csv", ...}.
// Prints results, writes files; returns the process exit code
// (0 ok, 1 fit failed, 2 bad input).
int calibrate_main(const std::vector<std::string>& args);

}  // namespace fiberdem::calibration
