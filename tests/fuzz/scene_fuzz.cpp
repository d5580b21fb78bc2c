// libFuzzer target: the scene reader plus Scene::validate() and the
// initial-state check (tests/fuzz/README.md). Any input must either parse or
// throw InputError; anything else (another exception, a crash, a sanitizer
// report, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string>

#include "fiberdem/io/scene_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // The first line may carry one --set override (the fuzzer mutates both).
  std::vector<std::string> sets;
  std::string body = text;
  if (text.rfind("#set ", 0) == 0) {
    const auto nl = text.find('\n');
    sets.push_back(text.substr(5, nl == std::string::npos ? std::string::npos : nl - 5));
    body = nl == std::string::npos ? std::string() : text.substr(nl + 1);
  }
  try {
    const fiberdem::Scene s = fiberdem::parse_scene(body, "fuzz.toml", sets);
    (void)s.validate();
  } catch (const fiberdem::InputError&) {
    // A clean refusal.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scene_fuzz: not an InputError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
