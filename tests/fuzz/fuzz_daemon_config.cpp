// stliod's own YAML (--config) into its strict loader. The sensor YAML it names is not opened:
// the fuzzer would pick the files (/dev/zero never ends); the shipped VLP-16 config stands in,
// read once. ConfigError (a YamlError) naming the key is the only expected failure.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stlio/daemon/daemon_config.hpp"
#include "stlio/yaml/yaml_error.hpp"

#ifndef STLIO_FUZZ_SENSOR_CONFIG
#error "STLIO_FUZZ_SENSOR_CONFIG: the sensor YAML that stands in for the one named"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const stlio::run::RunConfig sensor = stlio::run::loadRunConfig(STLIO_FUZZ_SENSOR_CONFIG);
  try {
    const stlio::daemon::DaemonConfig c = stlio::daemon::parseDaemonConfig(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz/stliod.yaml",
        [](const std::string&) { return sensor; });
    (void)c;
  } catch (const stlio::yaml::YamlError&) {
  }
  return 0;
}
