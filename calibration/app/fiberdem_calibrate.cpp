// Standalone `fiberdem-calibrate ARGS` == `fiberdem calibrate ARGS`, for use
// before (or without) the main fiberdem executable.
#include <string>
#include <vector>

#include "fiberdem/calibration/cli.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return fiberdem::calibration::calibrate_main(args);
}
