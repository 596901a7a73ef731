#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/learn/wm_trainer.hpp"
#include "test_util.hpp"

using namespace drs;
using namespace drs::learn;
namespace fs = std::filesystem;

namespace {
core::ReplayBuffer spriteReplay() {
  core::ReplayBuffer rb(test::replayConfig(16, 10000));
  test::fillSpriteWorld(rb, 600, 7);
  return rb;
}
// A directory of this process's own, removed with everything in it when the process ends.
struct TmpDir {
  fs::path path = fs::temp_directory_path() / ("drs_test_ckpt_" + std::to_string(::getpid()));
  TmpDir() { fs::create_directories(path); }
  ~TmpDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};
std::string tmpPath(const std::string& name) {
  static const TmpDir dir;
  return (dir.path / name).string();
}
void expectSameParameters(WorldModelTrainer& a, WorldModelTrainer& b) {
  auto pa = a.model()->named_parameters(), pb = b.model()->named_parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i)
    EXPECT_TRUE(torch::equal(pa[i].value(), pb[i].value())) << pa[i].key();
}
}  // namespace

TEST(Checkpoint, SaveLoadRoundTripsBitForBit) {
  auto cfg = test::tinyConfig({"world_model.batch=4", "world_model.length=8"});
  auto rb = spriteReplay();
  WorldModelTrainer a(cfg);
  for (int i = 0; i < 3; ++i) a.update(rb);
  const auto path = tmpPath("roundtrip.pt");
  a.save(path);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  auto cfg2 = cfg;
  cfg2.seed = 99;  // a different start: everything must come from the file
  WorldModelTrainer b(cfg2);
  b.load(path);
  expectSameParameters(a, b);
  EXPECT_EQ(b.updates(), 3);
  EXPECT_EQ(b.skipped(), 0);
}

TEST(Checkpoint, ResumeContinuesExactlyAsAnUninterruptedRun) {
  auto cfg = test::tinyConfig({"world_model.batch=4", "world_model.length=8"});
  auto rb = spriteReplay();
  WorldModelTrainer full(cfg);
  for (int i = 0; i < 6; ++i) full.update(rb);

  const auto path = tmpPath("resume.pt");
  {
    WorldModelTrainer first(cfg);
    for (int i = 0; i < 3; ++i) first.update(rb);
    first.save(path);
    // Work after the checkpoint that the crash loses: it must not influence the resumed run.
    first.update(rb);
  }
  torch::manual_seed(12345);  // disturb the global generator: load must restore it
  WorldModelTrainer resumed(cfg);
  resumed.load(path);
  for (int i = 0; i < 3; ++i) resumed.update(rb);
  EXPECT_EQ(resumed.updates(), 6);
  expectSameParameters(full, resumed);
}

TEST(Checkpoint, OtherArchitectureIsRefusedNamingTheFields) {
  auto cfg = test::tinyConfig({"world_model.batch=4", "world_model.length=8"});
  WorldModelTrainer a(cfg);
  const auto path = tmpPath("arch.pt");
  a.save(path);
  auto other = test::tinyConfig({"world_model.rssm.deter=32", "world_model.embed_head.units=32"});
  WorldModelTrainer b(other);
  try {
    b.load(path);
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("world_model.rssm.deter: 64 vs 32"), std::string::npos) << m;
    EXPECT_NE(m.find("world_model.embed_head.units: 64 vs 32"), std::string::npos) << m;
    EXPECT_NE(m.find(path), std::string::npos) << m;
  }
  // Non-architecture settings may differ (e.g. a new learning rate for a resumed run).
  WorldModelTrainer c(test::tinyConfig({"world_model.opt.lr=0.0001"}));
  EXPECT_NO_THROW(c.load(path));
}

TEST(Checkpoint, CorruptOrMissingFileIsADataError) {
  auto cfg = test::tinyConfig();
  WorldModelTrainer a(cfg);
  const auto path = tmpPath("corrupt.pt");
  std::ofstream(path) << "not a checkpoint";
  EXPECT_THROW(a.load(path), core::DataError);
  EXPECT_THROW(a.load(tmpPath("missing.pt")), core::DataError);
}
