#pragma once
// The effective configuration (file values and defaults) as JSON, in the YAML's key layout, so
// that summary.json shows exactly what ran.
#include <nlohmann/json.hpp>

#include "stlio/run/run_config.hpp"

namespace stlio::run {

nlohmann::ordered_json configJson(const RunConfig& config);

}  // namespace stlio::run
