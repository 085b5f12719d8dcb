#pragma once
// The downsampled scan as the registration and the long-term map M_v take it: each kept point in
// the body frame with its range-bearing measurement covariance. Shared by Lio and PosedMapping.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "stlio/core/iekf_update.hpp"
#include "stlio/core/lio.hpp"

namespace stlio {

// body: every point of `scan` in the body frame; kept: the downsampled points' indices.
std::vector<RegistrationPoint> registrationPoints(const Scan& scan,
                                                  const std::vector<Eigen::Vector3d>& body,
                                                  const std::vector<uint32_t>& kept,
                                                  const LioConfig& config);

}  // namespace stlio
