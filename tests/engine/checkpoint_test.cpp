// Checkpoint refusal: truncated, corrupted (one byte flipped) and
// version-mismatched files are refused with a CheckpointError that names the
// problem, and the simulation state stays exactly as it was.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

#include "engine/contact_engine.hpp"
#include "engine_scenes.hpp"
#include "fiberdem/io/checkpoint.hpp"
#include "fiberdem/version.hpp"

namespace fiberdem {
namespace {

namespace fs = std::filesystem;

template <class V>
bool same_bytes(const V& a, const V& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), a.size() * sizeof(typename V::value_type)) == 0;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void write_all(const fs::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << s;
}

// Everything load_checkpoint could touch, as bytes.
struct Snapshot {
  std::vector<Vec3> x, v, w, f, m;
  std::vector<Vec3> bond_shear;
  double time = 0.0;
  std::int64_t steps = 0;
  std::vector<Vec3> histories;
  std::vector<Vec3> wall_points;
  explicit Snapshot(Simulation& sim) {
    const auto& n = sim.nodes();
    x = n.x; v = n.v; w = n.w; f = n.f; m = n.m;
    for (const auto& b : sim.bond_states()) bond_shear.push_back(b.shear_force);
    time = sim.time();
    steps = sim.step_count();
    auto* ce = sim.contacts();
    for (const auto& p : ce->pairs()) histories.push_back(p.history.tangential_force);
    for (const auto& h : ce->wall_histories()) histories.push_back(h.tangential_force);
    for (const auto& wl : ce->walls()) wall_points.push_back(wl.spec.point);
  }
  bool operator==(const Snapshot& o) const {
    return same_bytes(x, o.x) && same_bytes(v, o.v) && same_bytes(w, o.w) && same_bytes(f, o.f) &&
           same_bytes(m, o.m) && same_bytes(bond_shear, o.bond_shear) && time == o.time &&
           steps == o.steps && same_bytes(histories, o.histories) &&
           same_bytes(wall_points, o.wall_points);
  }
};

class CheckpointRefusal : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fiberdem_engine_ckpt_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    scene_ = test::pour_scene(40);
    Simulation src(scene_);
    for (int k = 0; k < 400; ++k) src.step();
    good_ = dir_ / "good.bin";
    save_checkpoint(src, good_);
    bytes_ = read_all(good_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Loads `file` into a simulation that is elsewhere in its run and checks
  // that the refusal mentions `why` and left the state untouched.
  void expect_refused(const fs::path& file, const std::string& why) {
    Simulation sim(scene_);
    for (int k = 0; k < 150; ++k) sim.step();
    const Snapshot before(sim);
    try {
      load_checkpoint(sim, file, RestoreMode::resume);
      ADD_FAILURE() << file << " was accepted";
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos)
          << "message does not name the file: " << e.what();
    }
    EXPECT_TRUE(Snapshot(sim) == before) << "state modified by a refused checkpoint";
  }

  fs::path dir_, good_;
  Scene scene_;
  std::string bytes_;
};

TEST_F(CheckpointRefusal, ValidFileIsAcceptedAndRestoresTheSavedStep) {
  Simulation sim(scene_);
  load_checkpoint(sim, good_, RestoreMode::resume);
  EXPECT_EQ(sim.step_count(), 400);
}

TEST_F(CheckpointRefusal, TruncatedFileIsRefused) {
  const fs::path p = dir_ / "truncated.bin";
  write_all(p, bytes_.substr(0, bytes_.size() - 17));
  expect_refused(p, "truncated");
  write_all(p, bytes_.substr(0, 20));  // inside the header
  expect_refused(p, "refused");
}

TEST_F(CheckpointRefusal, OneFlippedByteIsRefusedAsCorrupt) {
  const fs::path p = dir_ / "corrupt.bin";
  for (const std::size_t at : {std::size_t{40}, bytes_.size() / 2, bytes_.size() - 1}) {
    std::string b = bytes_;
    b[at] = static_cast<char>(b[at] ^ 0x10);
    write_all(p, b);
    expect_refused(p, "checksum");
  }
}

TEST_F(CheckpointRefusal, OtherFormatVersionIsRefused) {
  const fs::path p = dir_ / "version.bin";
  std::string b = bytes_;
  const std::int32_t other = checkpoint_format_version + 1;
  std::memcpy(b.data() + 8, &other, sizeof other);  // after the 8-byte magic
  write_all(p, b);
  expect_refused(p, "format version " + std::to_string(other));
}

TEST_F(CheckpointRefusal, CheckpointOfAnotherSceneIsRefused) {
  Scene other = test::pour_scene(30);
  Simulation src(other);
  const fs::path p = dir_ / "other.bin";
  save_checkpoint(src, p);
  expect_refused(p, "entries where the scene has");
}

}  // namespace
}  // namespace fiberdem
