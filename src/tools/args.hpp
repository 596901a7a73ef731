#pragma once
// The one argument parser of the drs subcommands: "--key value", "--key=value", bare "--flag"
// (or "--flag=false"), repeatable options (--set a=1 --set b=2) and -h / --help.
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "dr_strategy/core/error.hpp"

namespace drs::tool {

/// -h or --help: `drs` prints `usage` (the command's; empty: the tool's) and exits 0.
struct HelpRequested {
  std::string usage;
};

/// A bad command line: `drs` prints the message, then `usage` (the command's; empty: the tool's),
/// and exits 2.
class UsageError : public core::InvalidInput {
 public:
  UsageError(const std::string& msg, std::string usage) : core::InvalidInput(msg), usage_(std::move(usage)) {}
  const std::string& usage() const { return usage_; }

 private:
  std::string usage_;
};

/// Parsed options of one subcommand. Unknown, repeated-without-value or missing options and
/// values of the wrong type throw UsageError naming the option.
class Args {
 public:
  /// `options` lists the accepted option names without dashes that take a value, `flags` those
  /// that take none; `usage` is the command's own usage text (optional).
  Args(const std::vector<std::string>& argv, const std::set<std::string>& options,
       const std::set<std::string>& flags = {}, std::string usage = "")
      : usage_(std::move(usage)) {
    for (std::size_t i = 0; i < argv.size(); ++i) {
      const std::string& a = argv[i];
      if (a == "-h" || a == "--help") throw HelpRequested{usage_};
      if (a.rfind("--", 0) != 0) fail("unexpected argument '" + a + "'");
      std::string key = a.substr(2), value;
      const auto eq = key.find('=');
      if (eq != std::string::npos) {
        value = key.substr(eq + 1);
        key = key.substr(0, eq);
        if (!options.count(key) && !flags.count(key)) fail("unknown option --" + key);
      } else if (flags.count(key)) {
        value = "true";
      } else {
        if (!options.count(key)) fail("unknown option --" + key);
        if (i + 1 >= argv.size()) fail("option --" + key + " needs a value");
        value = argv[++i];
      }
      values_[key] = value;
      lists_[key].push_back(value);
    }
  }
  /// The command's usage text given to the constructor.
  const std::string& usage() const { return usage_; }
  /// Throws UsageError with `msg` and the command's usage.
  [[noreturn]] void fail(const std::string& msg) const { throw UsageError(msg, usage_); }
  /// True if the option was given.
  bool has(const std::string& k) const { return values_.count(k) > 0; }
  /// The value of a required option (its last one if repeated).
  std::string str(const std::string& k) const {
    auto it = values_.find(k);
    if (it == values_.end()) fail("missing required option --" + k);
    return it->second;
  }
  /// The value of an option, or `fallback`.
  std::string str(const std::string& k, const std::string& fallback) const { return has(k) ? str(k) : fallback; }
  /// An integer option, or `fallback`; a value that is not an integer throws.
  long long integer(const std::string& k, long long fallback) const {
    if (!has(k)) return fallback;
    const std::string v = str(k);
    try {
      std::size_t pos = 0;
      const long long x = std::stoll(v, &pos);
      if (pos == v.size()) return x;
    } catch (const std::exception&) {
    }
    fail("option --" + k + " expects an integer, got '" + v + "'");
  }
  /// A number option, or `fallback`; a value that is not a number throws.
  double number(const std::string& k, double fallback) const {
    if (!has(k)) return fallback;
    const std::string v = str(k);
    try {
      std::size_t pos = 0;
      const double x = std::stod(v, &pos);
      if (pos == v.size()) return x;
    } catch (const std::exception&) {
    }
    fail("option --" + k + " expects a number, got '" + v + "'");
  }
  /// Every value of a repeatable option, in order (e.g. --set a=1 --set b=2).
  std::vector<std::string> list(const std::string& k) const {
    auto it = lists_.find(k);
    return it == lists_.end() ? std::vector<std::string>{} : it->second;
  }
  /// True if a flag was given (and not as --flag=false).
  bool flag(const std::string& k) const { return has(k) && values_.at(k) != "false"; }

 private:
  std::string usage_;
  std::map<std::string, std::string> values_;
  std::map<std::string, std::vector<std::string>> lists_;
};

}  // namespace drs::tool
