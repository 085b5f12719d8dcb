// A sensor config (the YAML of stlio-run and of stliod's `sensor`) into the strict loader.
// ConfigError (a YamlError) naming the key is the only expected failure.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stlio/run/run_config.hpp"
#include "stlio/yaml/yaml_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const stlio::run::RunConfig c =
        stlio::run::parseRunConfig(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
    (void)c;
  } catch (const stlio::yaml::YamlError&) {
  }
  return 0;
}
