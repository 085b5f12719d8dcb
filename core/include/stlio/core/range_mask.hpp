#pragma once
// Which points of a scan lie within [min_range, max_range] of the LiDAR (the rest are FILTERED).
#include <cstdint>
#include <vector>

#include "stlio/core/scan.hpp"

namespace stlio {

std::vector<uint8_t> rangeMask(const Scan& scan, double min_range, double max_range);

}  // namespace stlio
