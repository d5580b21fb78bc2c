// The shipped scenes (data/scenes/**.toml) and their default output folders
// (issue 18, item 3): no two share one, and every compression's pour
// (packing.from_scene) is a shipped scene whose folder it reads.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <filesystem>
#include <map>
#include <string>

#include "fiberdem/io/scene_io.hpp"

namespace fs = std::filesystem;

namespace {
// 13 shipped scenes on 2026-12-22: a lost folder would shrink the set.
constexpr std::size_t kShippedScenes = 13;

std::vector<fs::path> shipped_scenes() {
  std::vector<fs::path> v;
  for (const auto& e :
       fs::recursive_directory_iterator(fs::path(FIBERDEM_TEST_SOURCE_DIR) / "data" / "scenes"))
    if (e.is_regular_file() && e.path().extension() == ".toml") v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}
}  // namespace

TEST(ShippedScenes, DefaultOutputFoldersAreDistinct) {
  const auto scenes = shipped_scenes();
  ASSERT_GE(scenes.size(), kShippedScenes);
  std::map<fs::path, fs::path> owner;
  for (const auto& s : scenes) {
    const fs::path dir = fiberdem::default_output_dir_of(s).lexically_normal();
    const auto [it, fresh] = owner.emplace(dir, s);
    EXPECT_TRUE(fresh) << s << " and " << it->second << " both write " << dir;
  }
}

TEST(ShippedScenes, EveryFromSceneNamesAShippedPour) {
  int found = 0;
  for (const auto& s : shipped_scenes()) {
    const toml::table t = toml::parse_file(s.string());
    const auto from_scene = t.at_path("packing.from_scene").value<std::string>();
    if (!from_scene) continue;
    ++found;
    const fs::path pour = (s.parent_path() / *from_scene).lexically_normal();
    EXPECT_TRUE(fs::is_regular_file(pour)) << s << ": packing.from_scene = " << *from_scene;
    // The pour itself starts from nothing (no chain of checkpoints).
    const toml::table p = toml::parse_file(pour.string());
    EXPECT_FALSE(p.at_path("packing.from_scene")) << pour;
    EXPECT_NE(fiberdem::default_output_dir_of(pour), fiberdem::default_output_dir_of(s));
  }
  EXPECT_EQ(found, 4);  // quick, small, tradeoff, paper
}

TEST(ShippedScenes, DefaultOutputDirOfAFileWithoutDirIsOutStem) {
  const fs::path head_on = fs::path(FIBERDEM_TEST_SOURCE_DIR) / "data/scenes/examples/head_on.toml";
  EXPECT_EQ(fiberdem::default_output_dir_of(head_on), fs::path("out/head_on"));
  EXPECT_EQ(fiberdem::default_output_dir_of(fs::path(FIBERDEM_TEST_SOURCE_DIR) /
                                            "data/scenes/quick/pack.toml"),
            fs::path("out/quick/pack"));
}
