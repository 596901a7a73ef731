#include <gtest/gtest.h>

#include "dr_strategy/core/yaml_path.hpp"
#include "dr_strategy/core/yaml_util.hpp"

using namespace drs;

namespace {
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(YamlField, MissingFieldNamesFileAndPath) {
  auto root = core::YamlField::parse("a: {b: 1}", "cfg.yaml");
  std::string msg = errorOf([&] { root["a"]["c"].as<int>(); });
  EXPECT_NE(msg.find("cfg.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("a.c"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing"), std::string::npos) << msg;
}

TEST(YamlField, WrongTypeNamesTheValue) {
  auto root = core::YamlField::parse("a: {b: hello, v: [1, x]}", "cfg.yaml");
  std::string msg = errorOf([&] { root["a"]["b"].as<double>(); });
  EXPECT_NE(msg.find("a.b"), std::string::npos) << msg;
  EXPECT_NE(msg.find("hello"), std::string::npos) << msg;
  msg = errorOf([&] { root["a"]["v"].as<std::vector<int>>(); });
  EXPECT_NE(msg.find("a.v[1]"), std::string::npos) << msg;
}

TEST(YamlField, ValuesAndFallbacks) {
  auto root = core::YamlField::parse("n: 3\nx: 2.5\nflag: true\nl: [1, 2]\n", "t");
  EXPECT_EQ(root["n"].as<int>(), 3);
  EXPECT_DOUBLE_EQ(root["x"].as<double>(), 2.5);
  EXPECT_TRUE(root["flag"].as<bool>());
  EXPECT_EQ(root["l"].as<std::vector<int>>(), (std::vector<int>{1, 2}));
  EXPECT_EQ(root.get<int>("absent", 7), 7);
  EXPECT_THROW(root.get<int>("x", 7), core::ConfigError);  // present but not an int
  EXPECT_THROW(core::YamlField::parse("a: [1, 2", "bad.yaml"), core::ConfigError);
  EXPECT_THROW(core::YamlField::loadFile("/nonexistent.yaml"), core::ConfigError);
}

TEST(YamlPath, FindsDottedFieldsWithoutInsertingThem) {
  EXPECT_EQ(core::splitDotted("agent.achiever.reward"), (std::vector<std::string>{"agent", "achiever", "reward"}));
  EXPECT_EQ(core::joinDotted({"a", "b"}), "a.b");
  YAML::Node doc = YAML::Load("a: {b: {c: 3}, s: [1]}");
  const std::string before = YAML::Dump(doc);
  EXPECT_EQ(core::findPath(doc, core::splitDotted("a.b.c")).as<int>(), 3);
  EXPECT_FALSE(core::findPath(doc, core::splitDotted("a.b.x")).IsDefined());
  EXPECT_FALSE(core::findPath(doc, core::splitDotted("a.s.x")).IsDefined());  // a sequence has no keys
  EXPECT_FALSE(core::findPath(doc, core::splitDotted("a.b.c.d")).IsDefined());
  EXPECT_EQ(YAML::Dump(doc), before);  // looking inserted nothing
}
