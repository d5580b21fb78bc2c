#pragma once
// Where the shipped files live (scenes and references in data/, plotting
// scripts): <prefix>/share/fiberdem next to <prefix>/bin of the running
// executable. `cmake --install build --prefix DIR` puts them in
// DIR/share/fiberdem; the build tree has build/share/fiberdem linking to the
// source tree (made at configure time). Nothing is compiled in, so an
// installed tree can be moved anywhere.
#include <filesystem>
#include <string>

namespace fiberdem {

struct Resources {
  std::filesystem::path root;  // <prefix>/share/fiberdem
  std::filesystem::path data() const { return root / "data"; }
  std::filesystem::path scripts() const { return root / "scripts"; }
  std::filesystem::path calibration_scripts() const { return root / "calibration" / "scripts"; }
};

// The running executable (/proc/self/exe).
std::filesystem::path executable_path();
// `root` when given (a caller's option), else the folder found from the
// executable: <exe dir>/../share/fiberdem.
Resources find_resources(const std::filesystem::path& root = {});
// The Python interpreter for the plotting scripts (found at configure time;
// a system path, not the source tree).
std::string python_interpreter();

}  // namespace fiberdem
