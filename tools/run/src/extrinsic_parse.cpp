#include "extrinsic_parse.hpp"

#include <cmath>

namespace stlio::run {

Eigen::Isometry3d readExtrinsic(yaml::StrictMap m) {
  constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const std::vector<double> t = m.numbers("translation", 3);
  if (!t.empty()) pose.translation() = Eigen::Vector3d(t[0], t[1], t[2]);

  const std::vector<double> rpy = m.numbers("rpy_deg", 3);
  const std::vector<double> q = m.numbers("quaternion", 4);
  if (!rpy.empty() && !q.empty())
    throw ConfigError(m.where("quaternion") + ": give either rpy_deg or quaternion, not both");
  if (!rpy.empty()) {
    pose.linear() = (Eigen::AngleAxisd(rpy[2] * kDegToRad, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(rpy[1] * kDegToRad, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(rpy[0] * kDegToRad, Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
  }
  if (!q.empty()) {
    const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);  // Eigen's constructor takes w first
    // A quaternion far from unit length is a typo or a wrong element order, not rounding.
    if (std::abs(quat.norm() - 1.0) > 1e-3)
      throw ConfigError(m.where("quaternion") + ": [x, y, z, w] must have unit length (norm " +
                        std::to_string(quat.norm()) + ")");
    pose.linear() = quat.normalized().toRotationMatrix();
  }
  m.finish();
  return pose;
}

}  // namespace stlio::run
