#pragma once
// Parser for the expected-values files tests/io/write_reference_bags.py writes (format in
// reference_common.py: Expected). Floats are hex, so parsing is bit-exact.
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace stlio::io::test {

struct ExpectedPoint {
  uint32_t index = 0;
  float x = 0.f, y = 0.f, z = 0.f, intensity = 0.f;
  uint16_t ring = 0;
  double time = 0.0;  // since the scan's first point
};

struct ExpectedScan {
  uint32_t msg_index = 0;
  int64_t stamp_ns = 0;
  uint32_t input_points = 0;
  uint32_t non_finite = 0;
  double start_time = 0.0;
  double end_time = 0.0;
  bool sampled = false;  // points is a sample of the finite points, not all of them
  std::vector<ExpectedPoint> points;
};

struct ExpectedImu {
  int64_t stamp_ns = 0;
  std::string frame;
  std::vector<double> values;  // qw qx qy qz wx wy wz ax ay az cov_o[0] cov_a[8]
};

struct ExpectedFile {
  std::vector<ExpectedScan> scans;
  std::vector<ExpectedImu> imus;
};

struct ManifestCase {
  std::string name, topic, kind, convention, stamp;
};

inline double parseHex(const std::string& token) {
  char* end = nullptr;
  const double value = std::strtod(token.c_str(), &end);
  if (end == token.c_str() || *end != '\0') throw std::runtime_error("bad number " + token);
  return value;
}

inline std::ifstream openOrThrow(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error("cannot open " + path +
                             " (written at build time by tests/io/write_reference_bags.py)");
  }
  return in;
}

inline ExpectedFile readExpected(const std::string& path) {
  std::ifstream in = openOrThrow(path);
  ExpectedFile file;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string kind;
    s >> kind;
    if (kind == "scan") {
      ExpectedScan scan;
      std::string start, end, listed, mode;
      s >> scan.msg_index >> scan.stamp_ns >> scan.input_points >> scan.non_finite >> start >>
          end >> listed >> mode;
      scan.start_time = parseHex(start);
      scan.end_time = parseHex(end);
      scan.sampled = mode == "sampled";
      file.scans.push_back(scan);
    } else if (kind == "p") {
      ExpectedPoint p;
      std::string x, y, z, intensity, time;
      s >> p.index >> x >> y >> z >> intensity >> p.ring >> time;
      p.x = static_cast<float>(parseHex(x));
      p.y = static_cast<float>(parseHex(y));
      p.z = static_cast<float>(parseHex(z));
      p.intensity = static_cast<float>(parseHex(intensity));
      p.time = parseHex(time);
      if (file.scans.empty()) throw std::runtime_error(path + ": point before scan");
      file.scans.back().points.push_back(p);
    } else if (kind == "imu") {
      ExpectedImu imu;
      s >> imu.stamp_ns >> imu.frame;
      std::string token;
      while (s >> token) imu.values.push_back(parseHex(token));
      file.imus.push_back(imu);
    }
  }
  return file;
}

inline std::vector<ManifestCase> readManifest(const std::string& path) {
  std::ifstream in = openOrThrow(path);
  std::vector<ManifestCase> cases;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    ManifestCase c;
    if (s >> tag >> c.name >> c.topic >> c.kind >> c.convention >> c.stamp && tag == "case") {
      cases.push_back(c);
    }
  }
  return cases;
}

}  // namespace stlio::io::test
