#include <catch2/catch.hpp>

#include <filesystem>

#include "stlio/sim/scenario.hpp"

using namespace stlio::sim;

namespace {
const char* kMinimal = R"(
name: t
duration: 1
trajectory:
  waypoints: [[0, 0], [10, 0]]
)";
}  // namespace

TEST_CASE("every scenario of the library parses, for every sensor") {
  const std::filesystem::path dir = std::filesystem::path(STLIO_SOURCE_DIR) / "config/scenarios";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    INFO(entry.path());
    const Scenario sc = loadScenario(entry.path().string());
    CHECK_FALSE(sc.statics.empty());
    CHECK_FALSE(sc.objects.empty());
    for (const char* model : {"vlp16", "hdl32e", "os1-64", "os1-128", "mid360", "avia"})
      CHECK(loadScenario(entry.path().string(), model).sensor.name == model);
  }
  CHECK(count >= 4);
  CHECK(parseScenario(builtinScenarioYaml(), "builtin").name == "street_walk");
}

TEST_CASE("unknown keys and bad values are errors naming the key") {
  CHECK_NOTHROW(parseScenario(kMinimal, "t.yaml"));
  CHECK_THROWS_WITH(parseScenario(std::string(kMinimal) + "sensr: {model: vlp16}\n", "t.yaml"),
                    Catch::Contains("t.yaml.sensr: unknown key"));
  CHECK_THROWS_WITH(parseScenario(std::string(kMinimal) + "sensor: {model: vlp17}\n", "t.yaml"),
                    Catch::Contains("unknown sensor model 'vlp17'"));
  CHECK_THROWS_WITH(parseScenario(std::string(kMinimal) + "sensor: {rate: -1}\n", "t.yaml"),
                    Catch::Contains("t.yaml.sensor.rate: must be > 0"));
  CHECK_THROWS_WITH(
      parseScenario(std::string(kMinimal) + "objects: {list: [{kind: tank}]}\n", "t.yaml"),
      Catch::Contains("unknown object kind 'tank'"));
  CHECK_THROWS_WITH(parseScenario("duration: 1\n", "t.yaml"),
                    Catch::Contains("t.yaml.trajectory: missing"));
  CHECK_THROWS_WITH(parseScenario("trajectory: [1, 2\n", "t.yaml"),
                    Catch::Contains("YAML syntax error"));
}

TEST_CASE("object ids are unique and start at 1") {
  const Scenario sc = parseScenario(builtinScenarioYaml(), "builtin");
  for (size_t i = 0; i < sc.objects.size(); ++i) CHECK(sc.objects[i].id == i + 1);
}
