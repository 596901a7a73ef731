#pragma once
// The value checks every config parser shares (world files, run configs, agent sections).
#include "dr_strategy/core/yaml_util.hpp"

namespace drs::core {

/// f.as<int>() that must be > 0; throws ConfigError "expected a positive integer" naming the field.
int positiveInt(const YamlField& f);
/// f.as<double>() that must be finite and > 0; throws ConfigError "expected a positive number".
double positiveNumber(const YamlField& f);

}  // namespace drs::core
