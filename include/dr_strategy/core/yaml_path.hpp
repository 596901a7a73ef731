#pragma once
// Dotted field paths ("agent.achiever.reward") into YAML documents: the run configs' overrides,
// their renamed fields and `drs config --get` walk them the same way.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace drs::core {

/// "a.b.c" -> {"a", "b", "c"}.
std::vector<std::string> splitDotted(const std::string& dotted);
/// {"a", "b", "c"} -> "a.b.c".
std::string joinDotted(const std::vector<std::string>& keys);
/// The node at `keys` under `node`, or an undefined node if any key is missing (looking never
/// inserts a key, as yaml-cpp's non-const operator[] would).
YAML::Node findPath(const YAML::Node& node, const std::vector<std::string>& keys);

}  // namespace drs::core
