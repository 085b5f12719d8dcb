#include "run_test_data.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "stlio/io/bag.hpp"
#include "stlio/io/cloud_layout.hpp"
#include "stlio/sim/scenario.hpp"
#include "stlio/sim/simulator.hpp"

namespace fs = std::filesystem;

namespace stlio::run::test {

namespace {

std::string simulateFile(const std::string& dir, const std::string& name, const std::string& model,
                         double duration, bool frames = false) {
  const fs::path scenario = fs::path(STLIO_SOURCE_DIR) / "config/scenarios" / (name + ".yaml");
  sim::Scenario sc = sim::parseScenario(slurp(scenario.string()), scenario.string(), model);
  sc.duration = duration;
  sim::SimOptions options;
  options.out_dir = (fs::path(dir) / "sim").string();
  options.benchmark_frames = frames;
  fs::remove_all(dir);
  sim::runSimulation(sc, options);
  return (fs::path(options.out_dir) / "data.bag").string();
}

}  // namespace

std::string simulate(const std::string& dir, const std::string& model, double duration) {
  return simulateFile(dir, "street_walk", model, duration);
}

std::string simulateWithFrames(const std::string& dir, const std::string& model, double duration) {
  return simulateFile(dir, "street_walk", model, duration, true);
}

std::string simulateScenario(const std::string& dir, const std::string& name, double duration) {
  return simulateFile(dir, name, "", duration);
}

std::string sensorConfig(const std::string& model) {
  return (fs::path(STLIO_SOURCE_DIR) / "config/sensors" / (model + ".yaml")).string();
}

std::vector<InputCloud> readInputClouds(const std::string& bag) {
  std::vector<InputCloud> out;
  io::BagHandlers h;
  h.cloud = [&](const std::string&, int64_t, const io::PointCloud2Message& m) {
    const io::CloudLayout layout(m);
    const io::FieldAccess x = *layout.field("x"), y = *layout.field("y"), z = *layout.field("z");
    InputCloud c{m.header.stamp_ns, m.header.frame_id, {}};
    for (size_t i = 0; i < layout.pointCount(); ++i) {
      for (const io::FieldAccess* f : {&x, &y, &z}) c.xyz.push_back(f->asFloat(layout.point(i)));
    }
    out.push_back(std::move(c));
  };
  h.livox = [&](const std::string&, int64_t, const io::LivoxCustomMessage& m) {
    InputCloud c{m.header.stamp_ns, m.header.frame_id, {}};
    for (const io::LivoxPoint& p : m.points) c.xyz.insert(c.xyz.end(), {p.x, p.y, p.z});
    out.push_back(std::move(c));
  };
  h.imu = [](const std::string&, int64_t, const io::ImuMessage&) {};
  io::BagReader(bag).read({}, h);
  return out;
}

std::vector<io::PointCloud2Message> readLabelClouds(const std::string& outputs_bag) {
  std::vector<io::PointCloud2Message> out;
  io::BagHandlers h;
  h.cloud = [&](const std::string&, int64_t, const io::PointCloud2Message& m) { out.push_back(m); };
  io::BagReader(outputs_bag).read({"/stlio/labels"}, h);
  return out;
}

std::vector<io::OdometryMessage> readOdometry(const std::string& outputs_bag) {
  std::vector<io::OdometryMessage> out;
  io::BagHandlers h;
  h.odometry = [&](const std::string&, int64_t, const io::OdometryMessage& m) { out.push_back(m); };
  const io::BagReader bag(outputs_bag);
  for (const io::BagTopic& t : bag.topics()) {
    if (t.name == "/stlio/odometry") bag.read({t.name}, h);  // absent when no scan had a pose
  }
  return out;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::vector<std::string> lines(const std::string& path) {
  std::istringstream in(slurp(path));
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace stlio::run::test
