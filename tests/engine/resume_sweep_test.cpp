// Restarting from a checkpoint taken at ANY step continues bit for bit.
// Found by this sweep (2026-12-14): wall-contact flags were not part of the
// checkpoint, so a wall history could outlive its contact after a resume
// (1 interruption point in 62 diverged). In-process, so it can try many
// interruption points cheaply; tests/engine/resume_test.cpp does the real
// kill of the executable.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <unistd.h>

#include "engine/contact_engine.hpp"
#include "engine_scenes.hpp"
#include "fiberdem/io/checkpoint.hpp"

namespace fiberdem {
namespace {

Simulation started(const Scene& sc) {
  Simulation s(sc);
  if (s.contacts()) {
    s.contacts()->place_walls(s);
    s.recompute_forces();
  }
  return s;
}

TEST(ResumeSweep, CheckpointAtAnyStepContinuesBitwise) {
  const Scene sc = test::pour_scene(40);
  constexpr int kSteps = 3000;
  Simulation ref = started(sc);
  for (int i = 0; i < kSteps; ++i) ref.step();
  const auto file = std::filesystem::temp_directory_path() /
                    ("fiberdem_resume_sweep_" + std::to_string(::getpid()) + ".bin");
  int contacts_seen = 0;
  for (int k = 0; k < kSteps; k += 61) {
    Simulation a = started(sc);
    for (int i = 0; i < k; ++i) a.step();
    save_checkpoint(a, file);
    Simulation b(sc);
    load_checkpoint(b, file, RestoreMode::resume);
    for (int i = k; i < kSteps; ++i) b.step();
    ASSERT_EQ(std::memcmp(b.nodes().x.data(), ref.nodes().x.data(), ref.nodes().x.size() * sizeof(Vec3)), 0)
        << "resume from step " << k << " diverged";
    contacts_seen += b.energies().contact_elastic > 0.0 ? 1 : 0;
  }
  std::filesystem::remove(file);
  EXPECT_GT(contacts_seen, 0) << "the scene never had contacts: the sweep would prove nothing";
}

}  // namespace
}  // namespace fiberdem
