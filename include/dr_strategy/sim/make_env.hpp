#pragma once
// Builds an Env from a world name (a file in worlds/) or a path to a world YAML file.
#include <memory>
#include <string>

#include "dr_strategy/core/env.hpp"

namespace drs::sim {

/// Options that are not part of the world file.
struct EnvOptions {
  int image_size = 64;  ///< observation width = height in pixels
};

/// Path of the world file for `name_or_path`: an existing path as is, else worlds/<name>.yaml.
/// Throws ConfigError listing the known worlds if neither exists.
std::string resolveWorldPath(const std::string& name_or_path);

/// Loads the world and makes its Env (rooms, maze or kitchen by the file's `type`).
std::unique_ptr<core::Env> makeEnv(const std::string& name_or_path, const EnvOptions& options = {});

}  // namespace drs::sim
