#pragma once
// Error types shared by every layer. Constructors throw these naming the file, field and value;
// nodes catch them at every callback and answer success=false with what().
#include <stdexcept>
#include <string>

namespace drs::core {

/// A configuration or world file is missing, malformed, or holds an invalid value.
class ConfigError : public std::runtime_error {
 public:
  /// `where` is the file (and field path), `what` the problem, e.g. ("worlds/a.yaml: rooms.grid", "expected 2 ints, got 'x'").
  ConfigError(const std::string& where, const std::string& what)
      : std::runtime_error(where + ": " + what) {}
};

/// An action, image or request that the callee refuses; the callee's state is unchanged.
class InvalidInput : public std::invalid_argument {
 public:
  /// Message names the offending input and value.
  explicit InvalidInput(const std::string& msg) : std::invalid_argument(msg) {}
};

/// A file on disk (checkpoint, replay chunk, bag) that cannot be used as it is.
class DataError : public std::runtime_error {
 public:
  /// Message names the file and what is wrong with it.
  explicit DataError(const std::string& msg) : std::runtime_error(msg) {}
};

}  // namespace drs::core
