#include "stlio/sim/scenario.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "stlio/sim/scene_generators.hpp"
#include "stlio/yaml/strict_map.hpp"

namespace stlio::sim {

// An alias, not a subclass: StrictMap throws YamlError itself, and a catch of ScenarioError
// must see those errors too.
using ScenarioError = yaml::YamlError;

namespace {

using yaml::StrictMap;

constexpr double kDeg = M_PI / 180.0;

SensorSpec parseSensor(StrictMap m, const std::string& override_model) {
  const std::string yaml_model = m.get<std::string>("model", "vlp16");
  const bool overridden = !override_model.empty() && override_model != yaml_model;
  SensorSpec s;
  try {
    s = defaultSensorSpec(parseSensorModel(overridden ? override_model : yaml_model));
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(m.where("model") + ": " + e.what());
  }
  // Sensor-specific keys only apply to the model the scenario names.
  auto specific = [&](auto read) {
    if (!overridden) read();
  };
  specific([&] { s.rate = m.positive("rate", s.rate); });
  specific([&] { s.range_min = m.nonNegative("range_min", s.range_min); });
  specific([&] { s.range_max = m.positive("range_max", s.range_max); });
  specific([&] { s.columns = m.get<int>("columns", s.columns); });
  specific([&] {
    if (m.has("format")) {
      try {
        s.format = parseCloudFormat(m.get<std::string>("format", ""));
      } catch (const std::invalid_argument& e) {
        throw ScenarioError(m.where("format") + ": " + e.what());
      }
    }
  });
  specific([&] { s.points_topic = m.get<std::string>("points_topic", s.points_topic); });
  specific([&] { s.imu_topic = m.get<std::string>("imu_topic", s.imu_topic); });
  specific([&] { s.frame_id = m.get<std::string>("frame_id", s.frame_id); });
  if (overridden) {  // mark them read: they are valid keys, deliberately not applied
    for (const char* k : {"rate", "range_min", "range_max", "columns", "format", "points_topic",
                          "imu_topic", "frame_id"})
      m.raw(k);
  }
  s.range_sigma = m.nonNegative("range_noise", s.range_sigma);
  s.dropout = m.nonNegative("dropout", s.dropout);
  if (s.dropout >= 1) throw ScenarioError(m.where("dropout") + ": must be < 1");
  if (s.columns != 512 && s.columns != 1024 && s.columns != 2048)
    throw ScenarioError(m.where("columns") + ": Ouster resolution must be 512, 1024 or 2048");
  if (s.range_min >= s.range_max)
    throw ScenarioError(m.where("range_min") + ": must be < range_max");
  StrictMap ex = m.child("extrinsic");
  s.body_T_lidar.translation() = ex.vec3("translation", s.body_T_lidar.translation());
  const Eigen::Vector3d rpy = ex.vec3("rpy_deg", Eigen::Vector3d::Zero()) * kDeg;
  s.body_T_lidar.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  ex.finish();
  m.finish();
  return s;
}

ImuSpec parseImu(StrictMap m, const SensorSpec& sensor) {
  ImuSpec s;
  s.rate = m.positive("rate", s.rate);
  const std::string unit = m.get<std::string>("unit", "sensor");
  if (unit == "sensor")
    s.in_g = sensor.imu_in_g;
  else if (unit == "g")
    s.in_g = true;
  else if (unit == "m/s^2")
    s.in_g = false;
  else
    throw ScenarioError(m.where("unit") + ": expected sensor, g or m/s^2 (got '" + unit + "')");
  s.gyro_noise_density = m.nonNegative("gyro_noise_density", s.gyro_noise_density);
  s.accel_noise_density = m.nonNegative("accel_noise_density", s.accel_noise_density);
  s.gyro_bias_walk = m.nonNegative("gyro_bias_walk", s.gyro_bias_walk);
  s.accel_bias_walk = m.nonNegative("accel_bias_walk", s.accel_bias_walk);
  s.gyro_bias_initial = m.nonNegative("gyro_bias_initial", s.gyro_bias_initial);
  s.accel_bias_initial = m.nonNegative("accel_bias_initial", s.accel_bias_initial);
  m.finish();
  return s;
}

TrajectorySpec parseTrajectory(StrictMap m) {
  TrajectorySpec s;
  const std::string motion = m.get<std::string>("motion", "walk");
  if (motion == "walk")
    s.kind = MotionKind::kWalk;
  else if (motion == "vehicle")
    s.kind = MotionKind::kVehicle;
  else
    throw ScenarioError(m.where("motion") + ": expected walk or vehicle (got '" + motion + "')");
  if (s.kind == MotionKind::kVehicle) {
    s.speed = 10;
    s.acceleration = 1.5;
    s.height = 1.9;
  }
  s.waypoints = m.points2("waypoints");
  if (s.waypoints.size() < 2) throw ScenarioError(m.where("waypoints") + ": need at least two");
  s.loop = m.get<bool>("loop", s.loop);
  s.speed = m.positive("speed", s.speed);
  s.acceleration = m.positive("acceleration", s.acceleration);
  s.height = m.positive("height", s.height);
  s.stationary_start = m.nonNegative("stationary_start", s.stationary_start);
  s.knot_spacing = m.positive("knot_spacing", s.knot_spacing);
  s.step_frequency = m.positive("step_frequency", s.step_frequency);
  s.bob_amplitude = m.nonNegative("bob_amplitude", s.bob_amplitude);
  s.sway_amplitude = m.nonNegative("sway_amplitude", s.sway_amplitude);
  s.roll_amplitude = m.nonNegative("roll_amplitude", s.roll_amplitude);
  s.pitch_amplitude = m.nonNegative("pitch_amplitude", s.pitch_amplitude);
  s.yaw_amplitude = m.nonNegative("yaw_amplitude", s.yaw_amplitude);
  m.finish();
  return s;
}

void parseWorld(StrictMap m, uint64_t seed, Scenario* sc) {
  if (m.has("ground")) {
    const YAML::Node g = m.raw("ground");
    if (g.IsScalar() && !g.as<bool>())
      sc->ground.reset();
    else if (!g.IsScalar()) {
      StrictMap gm(g, m.where("ground"));
      sc->ground = GroundPlane{gm.get<double>("height", 0.0)};
      gm.finish();
    }
  }
  m.forEach("boxes", [&](StrictMap& b) {
    StaticPrimitive p;
    p.kind = StaticPrimitive::Kind::kBox;
    p.box.center = b.vec3("center", Eigen::Vector3d::Zero());
    const Eigen::Vector3d size = b.vec3("size", Eigen::Vector3d::Ones());
    if ((size.array() <= 0).any()) throw ScenarioError(b.where("size") + ": must be > 0");
    p.box.half_size = 0.5 * size;
    p.box.yaw = b.get<double>("yaw_deg", 0.0) * kDeg;
    p.reflectivity = static_cast<float>(b.get<double>("reflectivity", 0.5));
    sc->statics.push_back(p);
  });
  m.forEach("cylinders", [&](StrictMap& c) {
    StaticPrimitive p;
    p.kind = StaticPrimitive::Kind::kCylinder;
    p.cylinder.center = c.vec2("center", Eigen::Vector2d::Zero());
    p.cylinder.radius = c.positive("radius", 0.2);
    p.cylinder.z_min = c.get<double>("base", 0.0);
    p.cylinder.z_max = p.cylinder.z_min + c.positive("height", 3.0);
    p.reflectivity = static_cast<float>(c.get<double>("reflectivity", 0.5));
    sc->statics.push_back(p);
  });
  m.forEach("streets", [&](StrictMap& s) {
    StreetSpec st;
    st.start = s.vec2("start", st.start);
    st.length = s.positive("length", st.length);
    st.half_width = s.positive("half_width", st.half_width);
    st.sidewalk = s.nonNegative("sidewalk", st.sidewalk);
    st.pole_spacing = s.nonNegative("pole_spacing", st.pole_spacing);
    st.tree_spacing = s.nonNegative("tree_spacing", st.tree_spacing);
    st.parked_car_share = s.nonNegative("parked_car_share", st.parked_car_share);
    st.cross_street_every = s.nonNegative("cross_street_every", st.cross_street_every);
    generateStreet(st, seed + sc->statics.size(), &sc->statics);
  });
  m.forEach("tunnels", [&](StrictMap& t) {
    TunnelSpec tu;
    tu.start = t.vec2("start", tu.start);
    tu.length = t.positive("length", tu.length);
    tu.width = t.positive("width", tu.width);
    tu.height = t.positive("height", tu.height);
    tu.feature_spacing = t.nonNegative("feature_spacing", tu.feature_spacing);
    generateTunnel(tu, &sc->statics);
  });
  m.forEach("scatter", [&](StrictMap& s) {
    ScatterSpec sp;
    sp.min = s.vec2("min", sp.min);
    sp.max = s.vec2("max", sp.max);
    sp.poles = s.get<int>("poles", sp.poles);
    sp.boxes = s.get<int>("boxes", sp.boxes);
    sp.keep_clear_min = s.vec2("keep_clear_min", sp.keep_clear_min);
    sp.keep_clear_max = s.vec2("keep_clear_max", sp.keep_clear_max);
    generateScatter(sp, seed + sc->statics.size(), &sc->statics);
  });
  m.finish();
}

void parseObjects(StrictMap m, uint64_t seed, Scenario* sc) {
  m.forEach("list", [&](StrictMap& o) {
    MovingObject obj;
    try {
      obj = objectOfKind(o.get<std::string>("kind", "pedestrian"));
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(o.where("kind") + ": " + e.what());
    }
    obj.size = o.vec3("size", obj.size);
    if (o.has("follow_sensor")) {
      StrictMap f = o.child("follow_sensor");
      obj.motion.kind = ObjectMotion::Kind::kFollowSensor;
      obj.motion.along = f.get<double>("along", obj.motion.along);
      obj.motion.lateral = f.get<double>("lateral", obj.motion.lateral);
      obj.motion.wander = f.nonNegative("wander", 0.0);
      f.finish();
    } else {
      obj.motion.waypoints = o.points2("path");
      if (obj.motion.waypoints.empty())
        throw ScenarioError(o.where("path") + ": an object needs a path or follow_sensor");
    }
    obj.motion.speed = o.nonNegative("speed", obj.motion.speed);
    obj.motion.start_time = o.nonNegative("start_time", 0.0);
    obj.motion.phase = o.nonNegative("phase", 0.0);
    obj.motion.loop = o.get<bool>("loop", true);
    sc->objects.push_back(obj);
  });
  m.forEach("crowds", [&](StrictMap& c) {
    CrowdSpec cs;
    cs.count = c.get<int>("count", cs.count);
    cs.radius_min = c.positive("radius_min", cs.radius_min);
    cs.radius_max = c.positive("radius_max", cs.radius_max);
    cs.wander = c.nonNegative("wander", cs.wander);
    generateCrowd(cs, seed + sc->objects.size(), &sc->objects);
  });
  m.forEach("walkers", [&](StrictMap& w) {
    WalkersSpec ws;
    ws.count = w.get<int>("count", ws.count);
    ws.min = w.vec2("min", ws.min);
    ws.max = w.vec2("max", ws.max);
    ws.speed_min = w.positive("speed_min", ws.speed_min);
    ws.speed_max = w.positive("speed_max", ws.speed_max);
    generateWalkers(ws, seed + sc->objects.size(), &sc->objects);
  });
  m.forEach("lanes", [&](StrictMap& l) {
    LaneSpec ls;
    ls.from = l.vec2("from", ls.from);
    ls.to = l.vec2("to", ls.to);
    ls.count = l.get<int>("count", ls.count);
    ls.speed_min = l.positive("speed_min", ls.speed_min);
    ls.speed_max = l.positive("speed_max", ls.speed_max);
    ls.truck_share = l.nonNegative("truck_share", ls.truck_share);
    generateTraffic(ls, seed + sc->objects.size(), &sc->objects);
  });
  m.finish();
}

}  // namespace

Scenario parseScenario(const std::string& yaml_text, const std::string& origin,
                       const std::string& sensor_override) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(origin + ": YAML syntax error: " + e.what());
  }
  StrictMap m(root, origin);
  Scenario sc;
  sc.name = m.get<std::string>("name", sc.name);
  sc.description = m.get<std::string>("description", "");
  sc.seed = m.get<uint64_t>("seed", sc.seed);
  sc.duration = m.positive("duration", sc.duration);
  sc.start_ns = static_cast<int64_t>(std::llround(m.positive("start_time", 1.7e9) * 1e9));
  sc.sensor = parseSensor(m.child("sensor"), sensor_override);
  sc.imu = parseImu(m.child("imu"), sc.sensor);
  if (!m.has("trajectory")) throw ScenarioError(origin + ".trajectory: missing");
  sc.trajectory = parseTrajectory(m.child("trajectory"));
  parseWorld(m.child("world"), sc.seed, &sc);
  parseObjects(m.child("objects"), sc.seed, &sc);
  m.finish();
  if (sc.objects.size() > 65535) throw ScenarioError(origin + ": more than 65535 moving objects");
  for (size_t i = 0; i < sc.objects.size(); ++i) sc.objects[i].id = static_cast<uint16_t>(i + 1);
  return sc;
}

Scenario loadScenario(const std::string& path, const std::string& sensor_override) {
  std::ifstream in(path);
  if (!in) throw ScenarioError("cannot open scenario file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return parseScenario(text.str(), path, sensor_override);
}

}  // namespace stlio::sim
