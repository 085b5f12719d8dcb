#pragma once
// Constants shared by the static-mapping tests: DBSCAN, the short-term static map M_scc, the
// static map, the spatial consistency check and the stage on synthetic scenes.
#include <limits>

namespace stlio::static_mapping_test {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kVoxel = 0.5;  // downsampling edge, the pipeline's default

}  // namespace stlio::static_mapping_test
