#pragma once
// The model tests' helpers: the paper's fiber as a Scene lives in
// tests/support/scene_builder.hpp (test::paper_fiber_scene, with the other
// scene builders); this header forwards to it and keeps the figure format.
#include <cstdio>
#include <string>

#include "scene_builder.hpp"

namespace fiberdem::test {

// Measured figures for RecordProperty (gtest --gtest_output=json), %.4g.
inline std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

}  // namespace fiberdem::test
