#include "registration_points.hpp"

#include "stlio/core/point_noise.hpp"

namespace stlio {

std::vector<RegistrationPoint> registrationPoints(const Scan& scan,
                                                  const std::vector<Eigen::Vector3d>& body,
                                                  const std::vector<uint32_t>& kept,
                                                  const LioConfig& config) {
  const Eigen::Matrix3d R_bl = config.body_T_lidar.linear();
  std::vector<RegistrationPoint> out(kept.size());
  for (size_t k = 0; k < kept.size(); ++k) {
    const ScanPoint& p = scan.points[kept[k]];
    const Eigen::Matrix3d lidar_cov = rangeBearingCovariance(
        Eigen::Vector3d(p.x, p.y, p.z), config.range_sigma, config.bearing_sigma);
    out[k].body = body[kept[k]];
    out[k].body_cov = R_bl * lidar_cov * R_bl.transpose();
  }
  return out;
}

}  // namespace stlio
