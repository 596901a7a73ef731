// The drs subcommands' one argument parser (src/tools/args.hpp).
#include <gtest/gtest.h>

#include "args.hpp"

using drs::tool::Args;
using drs::tool::HelpRequested;
using drs::tool::UsageError;

namespace {
std::string errorOf(const std::vector<std::string>& argv, const std::string& usage = "") {
  try {
    Args a(argv, {"world", "steps", "set"}, {"no-eval"}, usage);
    a.str("world");
    a.integer("steps", 0);
  } catch (const UsageError& e) {
    EXPECT_EQ(e.usage(), usage);
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Args, ValuesFlagsAndRepeatedOptions) {
  Args a({"--world", "four_rooms", "--steps=20", "--set", "a.b=1", "--set=c.d=2", "--no-eval"}, {"world", "steps", "set"},
         {"no-eval", "profile"});
  EXPECT_EQ(a.str("world"), "four_rooms");
  EXPECT_EQ(a.integer("steps", 0), 20);
  EXPECT_EQ(a.list("set"), (std::vector<std::string>{"a.b=1", "c.d=2"}));
  EXPECT_TRUE(a.flag("no-eval"));
  EXPECT_FALSE(a.flag("profile"));
  EXPECT_EQ(a.str("missing", "fallback"), "fallback");
  EXPECT_DOUBLE_EQ(a.number("missing", 0.5), 0.5);
  EXPECT_FALSE(Args({"--no-eval=false"}, {}, {"no-eval"}).flag("no-eval"));
}

TEST(Args, BadCommandLinesNameTheOptionAndCarryTheUsage) {
  EXPECT_EQ(errorOf({"--wrld", "x"}), "unknown option --wrld");
  EXPECT_EQ(errorOf({"--wrld=x"}, "usage: drs x"), "unknown option --wrld");
  EXPECT_EQ(errorOf({"four_rooms"}), "unexpected argument 'four_rooms'");
  EXPECT_EQ(errorOf({"--world"}), "option --world needs a value");
  EXPECT_EQ(errorOf({"--steps", "5"}), "missing required option --world");
  EXPECT_EQ(errorOf({"--world", "w", "--steps", "5x"}), "option --steps expects an integer, got '5x'");
  EXPECT_THROW(Args({"--x", "1e"}, {"x"}).number("x", 0), UsageError);
}

TEST(Args, HelpCarriesTheCommandsUsage) {
  try {
    Args({"--world", "w", "--help"}, {"world"}, {}, "usage: drs render");
    ADD_FAILURE() << "--help did not ask for help";
  } catch (const HelpRequested& h) {
    EXPECT_EQ(h.usage, "usage: drs render");
  }
  EXPECT_THROW(Args({"-h"}, {}), HelpRequested);
}
