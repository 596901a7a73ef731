#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include <yaml-cpp/yaml.h>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/learn/config.hpp"
#include "test_util.hpp"

using namespace drs;
using namespace drs::learn;

TEST(Config, PaperPresetHasTheReferenceSizes) {
  auto c = loadRunConfig(test::presetPath("paper"));
  const auto& w = c.world_model;
  EXPECT_EQ(w.image_size, 64);
  EXPECT_EQ(w.encoder.depth, 48);
  EXPECT_EQ(w.embedDim(), 1536);  // 2 x 2 x 384
  EXPECT_EQ(w.decoderOutSide(), 64);
  EXPECT_EQ(w.rssm.deter, 200);
  EXPECT_EQ(w.rssm.hidden, 200);
  EXPECT_EQ(w.rssm.stoch, 32);
  EXPECT_EQ(w.rssm.classes, 32);
  EXPECT_EQ(w.featDim(), 1224);
  EXPECT_DOUBLE_EQ(w.kl.free, 1.0);
  EXPECT_DOUBLE_EQ(w.kl.balance, 0.8);
  EXPECT_DOUBLE_EQ(w.opt.lr, 3e-4);
  EXPECT_DOUBLE_EQ(w.opt.eps, 1e-5);
  EXPECT_DOUBLE_EQ(w.opt.clip, 100);
  EXPECT_DOUBLE_EQ(w.opt.wd, 1e-6);
  EXPECT_EQ(w.batch, 50);
  EXPECT_EQ(w.length, 50);
  EXPECT_EQ(c.replay.capacity, 1000000u);
}

TEST(Config, AllPresetsLoadAndFit) {
  for (const char* p : {"paper", "cpu", "tiny"}) {
    auto c = loadRunConfig(test::presetPath(p));
    EXPECT_EQ(c.world_model.decoderOutSide(), c.world_model.image_size) << p;
    EXPECT_GE(c.world_model.encoderOutSide(), 1) << p;
  }
}

namespace {
// Every leaf of a YAML map as "a.b.c".
void leaves(const YAML::Node& n, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& kv : n) {
    const std::string k = prefix + kv.first.as<std::string>();
    if (kv.second.IsMap()) leaves(kv.second, k + ".", out);
    else out.insert(k);
  }
}
}  // namespace

TEST(Config, PresetsHoldOnlyDifferencesFromTheDefaultsWhichHaveEveryField) {
  std::set<std::string> all;
  leaves(YAML::LoadFile(test::presetPath("defaults")), "", all);
  for (const char* p : {"paper", "cpu", "tiny"}) {
    std::set<std::string> own, merged;
    leaves(YAML::LoadFile(test::presetPath(p)), "", own);
    for (const auto& k : own) EXPECT_TRUE(all.count(k)) << p << ": " << k << " is not in defaults.yaml";
    leaves(loadRunConfig(test::presetPath(p)).root, "", merged);
    EXPECT_EQ(merged, all) << p;
  }
  // A field a preset does not set takes the default; one it sets keeps the preset's value.
  auto cpu = loadRunConfig(test::presetPath("cpu")), paper = loadRunConfig(test::presetPath("paper"));
  EXPECT_DOUBLE_EQ(cpu.world_model.kl.free, paper.world_model.kl.free);
  EXPECT_EQ(cpu.world_model.image_size, 32);
  EXPECT_EQ(paper.world_model.image_size, 64);
}

TEST(Config, OverridesApplyAndTyposAreRefused) {
  auto c = loadRunConfig(test::presetPath("tiny"), {"world_model.rssm.deter=48", "threads=1"});
  EXPECT_EQ(c.world_model.rssm.deter, 48);
  EXPECT_EQ(c.threads, 1);
  EXPECT_THROW(loadRunConfig(test::presetPath("tiny"), {"world_model.rssm.detr=48"}), core::ConfigError);
  EXPECT_THROW(loadRunConfig(test::presetPath("tiny"), {"nonsense"}), core::ConfigError);
  try {
    loadRunConfig(test::presetPath("tiny"), {"world_model.rssm.deter=-3"});
    FAIL();
  } catch (const core::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("tiny.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("world_model.rssm.deter"), std::string::npos) << m;
    EXPECT_NE(m.find("-3"), std::string::npos) << m;
  }
}

TEST(Config, DefaultsFillFieldsAStoredConfigLacks) {
  // A run's config.yaml written before a field existed: the field can still be overridden when
  // the defaults supply it, and is refused (as a typo would be) when they do not.
  YAML::Node doc = YAML::Clone(loadRunConfig(test::presetPath("tiny")).root);  // complete, as runs store it
  doc["world_model"]["embed_head"].remove("grad");
  const std::string path = ::testing::TempDir() + "/old_config.yaml";
  {
    std::ofstream f(path);
    f << YAML::Dump(doc);
  }
  EXPECT_THROW(loadRunConfig(path, {"world_model.embed_head.grad=true"}), core::ConfigError);
  YAML::Node defaults;
  defaults["world_model"]["embed_head"]["grad"] = false;
  defaults["world_model"]["rssm"]["deter"] = 999;  // present in the file: the file wins
  auto c = loadRunConfig(path, {"world_model.embed_head.grad=true"}, defaults);
  EXPECT_TRUE(c.world_model.embed_head_grad);
  EXPECT_EQ(c.world_model.rssm.deter, loadRunConfig(test::presetPath("tiny")).world_model.rssm.deter);
  EXPECT_THROW(loadRunConfig(path, {"world_model.embed_head.gard=true"}, defaults), core::ConfigError);
}

TEST(Config, OldReplayChunkFieldLoadsAsReplayChunk) {
  // Runs stored before replay.chunk became the one field kept the agent's in agent.train.replay_chunk.
  YAML::Node doc = YAML::Clone(loadRunConfig(test::presetPath("tiny")).root);
  ASSERT_FALSE(doc["agent"]["train"]["replay_chunk"].IsDefined());
  doc["agent"]["train"]["replay_chunk"] = 250;
  doc["replay"].remove("chunk");
  const std::string path = ::testing::TempDir() + "/old_replay_chunk.yaml";
  auto write = [&] {
    std::ofstream f(path);
    f << YAML::Dump(doc);
  };
  write();
  auto c = loadRunConfig(path);
  EXPECT_EQ(c.replay.chunk, 250u);
  EXPECT_FALSE(c.root["agent"]["train"]["replay_chunk"].IsDefined());  // saved configs use the new field
  EXPECT_EQ(c.root["replay"]["chunk"].as<int>(), 250);
  {
    std::ofstream f(path);
    f << dumpRunConfig(c);
  }
  EXPECT_EQ(loadRunConfig(path).replay.chunk, 250u);  // as a run saves it again
  // Both fields, the same value (as the old presets had them): loads.
  doc["replay"]["chunk"] = 250;
  write();
  EXPECT_EQ(loadRunConfig(path).replay.chunk, 250u);
  // Both fields, two values: which one the run used is unknown, so it is refused naming both.
  doc["replay"]["chunk"] = 500;
  write();
  try {
    loadRunConfig(path);
    ADD_FAILURE() << "disagreeing replay chunk fields were accepted";
  } catch (const core::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("agent.train.replay_chunk (250)"), std::string::npos) << m;
    EXPECT_NE(m.find("replay.chunk (500)"), std::string::npos) << m;
  }
  // The old name as an override says the new one.
  try {
    loadRunConfig(test::presetPath("tiny"), {"agent.train.replay_chunk=20"});
    ADD_FAILURE() << "the old field was accepted as an override";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--set replay.chunk=20"), std::string::npos) << e.what();
  }
}

TEST(Config, DecoderThatDoesNotFitTheImageIsRefused) {
  EXPECT_THROW(loadRunConfig(test::presetPath("tiny"), {"world_model.decoder.kernels=[5, 6]"}), core::ConfigError);
  EXPECT_THROW(loadRunConfig(test::presetPath("tiny"), {"world_model.decoder.kind=deconv"}), core::ConfigError);
  // Channel counts: one per layer but the last, positive.
  const int n = static_cast<int>(loadRunConfig(test::presetPath("tiny")).world_model.decoder.kernels.size());
  std::string ok = "world_model.decoder.channels=[", short_list = "world_model.decoder.channels=[8]";
  for (int i = 0; i + 1 < n; ++i) ok += (i ? ", " : "") + std::to_string(8 * (i + 1));
  ok += "]";
  EXPECT_EQ(loadRunConfig(test::presetPath("tiny"), {ok}).world_model.decoder.channels.size(), static_cast<size_t>(n - 1));
  if (n != 2) EXPECT_THROW(loadRunConfig(test::presetPath("tiny"), {short_list}), core::ConfigError);
  EXPECT_THROW(loadRunConfig(test::presetPath("tiny"), {"world_model.decoder.channels=[0, 8, 8, 8, 8]"}), core::ConfigError);
  EXPECT_THROW(resolvePresetPath("no_such_preset_xyz"), core::ConfigError);
}

TEST(Config, ArchitectureDiffNamesFields) {
  auto a = loadRunConfig(test::presetPath("tiny")).world_model;
  auto b = a;
  EXPECT_TRUE(architectureDiff(a, b).empty());
  b.opt.lr = 1.0;  // not architecture
  EXPECT_TRUE(architectureDiff(a, b).empty());
  b.rssm.deter = 99;
  b.encoder.kernels = {4, 5};
  auto d = architectureDiff(a, b);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0], "world_model.encoder.kernels: [4, 4] vs [4, 5]");
  EXPECT_EQ(d[1], "world_model.rssm.deter: 64 vs 99");
}

TEST(Config, DumpRoundTrips) {
  auto c = loadRunConfig(test::presetPath("cpu"));
  c.world_model.action_dim = 3;
  auto text = dumpRunConfig(c);
  auto f = core::YamlField::parse(text, "dump");
  auto w = parseWorldModel(f["world_model"]);
  EXPECT_TRUE(architectureDiff(w, c.world_model).empty());
  EXPECT_EQ(w.action_dim, 3);
  EXPECT_DOUBLE_EQ(w.opt.lr, c.world_model.opt.lr);
}
