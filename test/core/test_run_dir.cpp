// The run directory's consistency rules (core, no torch): temp files of an interrupted write,
// the replay a checkpoint covers after a kill, a fresh start over a dead run's chunks.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/replay.hpp"
#include "dr_strategy/core/run_dir.hpp"

namespace fs = std::filesystem;
using namespace drs;

namespace {

std::string tempRun(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("drs_test_run_dir_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

core::ReplayConfig config() {
  core::ReplayConfig c;
  c.capacity = 1000;
  c.image_size = 4;
  c.action_dim = 2;
  c.chunk = 10;
  return c;
}

// Adds steps [from, to): every frame byte and both action values encode the step.
void addSteps(core::ReplayBuffer& rb, std::uint64_t from, std::uint64_t to) {
  for (std::uint64_t g = from; g < to; ++g) {
    core::Image im(4, 4);
    std::fill(im.data.begin(), im.data.end(), static_cast<std::uint8_t>(g % 251));
    rb.add(im, {static_cast<float>(g), 0.5f}, g == 0, false);
  }
}

void checkSteps(const core::ReplayBuffer& rb, std::uint64_t n) {
  ASSERT_EQ(rb.size(), n);
  for (std::uint64_t g = 0; g < n; ++g) {
    EXPECT_EQ(rb.action(g)[0], static_cast<float>(g)) << g;
    EXPECT_EQ(rb.frame(g)[0], g % 251) << g;
  }
}

int chunkFiles(const std::string& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::uint64_t k;
    n += core::ReplayBuffer::parseChunkName(e.path().filename().string(), &k);
  }
  return n;
}

core::RunState identity() {
  core::RunState s;
  s.world = "four_rooms";
  s.kind = "drstrategy";
  s.seed = 3;
  return s;
}

// Commits a checkpoint (a small file stands in for the agent's) at `frames`.
void commit(const core::RunDirectory& d, core::RunState& st, core::ReplayBuffer& rb, std::uint64_t frames) {
  st.frames = frames;
  st.updates = static_cast<std::int64_t>(frames / 10);
  d.commit(st, &rb, [&](const std::string& path) { std::ofstream(path) << "checkpoint at " << frames; });
}

}  // namespace

TEST(RunDirectory, AResumeDropsReplayWrittenAfterTheCheckpoint) {
  const std::string dir = tempRun("after_kill");
  core::RunDirectory d(dir);
  d.create();
  d.writeConfig("x: 1\n");
  core::RunState st = identity();
  {
    core::ReplayBuffer rb(config());
    rb.setSaveDir(d.replayDir());
    addSteps(rb, 0, 37);
    commit(d, st, rb, 36);
    addSteps(rb, 37, 64);  // chunks 3..5 written after the checkpoint; then a kill -9
  }
  ASSERT_TRUE(d.resumable());
  core::RunState back = d.resumeCheck(identity());
  EXPECT_EQ(back.frames, 36u);
  EXPECT_EQ(back.updates, 3);
  EXPECT_EQ(back.replay_steps, 37u);
  {
    core::ReplayBuffer rb(config());
    core::ReplayLoadReport rep = d.resumeReplay(rb, back);
    EXPECT_EQ(rep.steps, 37u);
    EXPECT_EQ(rep.steps_dropped, 60u - 37u);  // chunk files on disk held 60 steps (the open 4 never written)
    checkSteps(rb, 37);
    EXPECT_EQ(chunkFiles(d.replayDir()), 4);  // 0..2 whole, 3 with the checkpoint's 7 steps
    // The resumed run writes after the mark; a second resume sees one consistent stream.
    addSteps(rb, 37, 55);
    commit(d, back, rb, 54);
  }
  core::RunState again = d.readState();
  core::ReplayBuffer rb(config());
  core::ReplayLoadReport rep = d.resumeReplay(rb, again);
  EXPECT_EQ(rep.steps_dropped, 0u);
  EXPECT_EQ(rep.chunks_skipped, 0);
  checkSteps(rb, 55);
  EXPECT_EQ(again.replay_steps, 55u);
  fs::remove_all(dir);
}

TEST(RunDirectory, AResumeOfAnotherRunIsRefusedNamingBothValues) {
  const std::string dir = tempRun("refuse");
  core::RunDirectory d(dir);
  d.create();
  core::RunState st = identity();
  core::ReplayBuffer rb(config());
  rb.setSaveDir(d.replayDir());
  addSteps(rb, 0, 5);
  d.writeConfig("x: 1\n");
  commit(d, st, rb, 4);
  core::RunState other = identity();
  other.seed = 4;
  try {
    d.resumeCheck(other);
    ADD_FAILURE() << "resumed a run of another seed";
  } catch (const core::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(dir), std::string::npos) << m;
    EXPECT_NE(m.find("seed=3"), std::string::npos) << m;
  }
  fs::remove_all(dir);
}

TEST(RunDirectory, AFreshStartClearsADeadRunsChunks) {
  const std::string dir = tempRun("fresh");
  core::RunDirectory d(dir);
  d.create();
  {
    core::ReplayBuffer rb(config());
    rb.setSaveDir(d.replayDir());
    addSteps(rb, 0, 25);  // killed before the first checkpoint: two chunks, no state
  }
  ASSERT_FALSE(d.resumable());
  std::ostringstream log;
  d.clearStale(log);
  EXPECT_NE(log.str().find("2 replay chunks"), std::string::npos) << log.str();
  EXPECT_EQ(chunkFiles(d.replayDir()), 0);
  fs::remove_all(dir);
}

TEST(RunDirectory, TempFilesOfAnInterruptedWriteAreRemovedAndReported) {
  const std::string dir = tempRun("tmp");
  core::RunDirectory d(dir);
  d.create();
  fs::create_directories(d.replayDir());
  std::ofstream(d.checkpointPath() + ".tmp") << "half a checkpoint";
  std::ofstream(d.replayDir() + "/" + core::ReplayBuffer::chunkName(2) + ".tmp") << "half a chunk";
  std::ofstream(d.checkpointPath()) << "the old checkpoint";
  std::ostringstream log;
  auto removed = d.removeTemps(log);
  EXPECT_EQ(removed.size(), 2u);
  EXPECT_FALSE(fs::exists(d.checkpointPath() + ".tmp"));
  EXPECT_TRUE(fs::exists(d.checkpointPath()));
  EXPECT_NE(log.str().find("checkpoint.pt.tmp"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("interrupted"), std::string::npos) << log.str();
  std::ostringstream quiet;
  EXPECT_TRUE(d.removeTemps(quiet).empty());
  EXPECT_TRUE(quiet.str().empty());
  fs::remove_all(dir);
}

TEST(RunDirectory, AnOlderStateWithoutAReplayMarkLoadsEveryChunk) {
  const std::string dir = tempRun("older");
  core::RunDirectory d(dir);
  d.create();
  {
    core::ReplayBuffer rb(config());
    rb.setSaveDir(d.replayDir());
    addSteps(rb, 0, 23);
    rb.flush();
  }
  std::ofstream(d.statePath()) << "world: four_rooms\nkind: drstrategy\nseed: 3\nframes: 22\n";
  core::RunState st = d.readState();
  EXPECT_FALSE(st.has_replay);
  EXPECT_EQ(st.updates, -1);
  core::ReplayBuffer rb(config());
  EXPECT_EQ(d.resumeReplay(rb, st).steps, 23u);
  checkSteps(rb, 23);
  fs::remove_all(dir);
}
