#include "stlio/core/range_mask.hpp"

#include <cstddef>

namespace stlio {

std::vector<uint8_t> rangeMask(const Scan& scan, double min_range, double max_range) {
  std::vector<uint8_t> mask(scan.points.size(), 0);
  const double lo2 = min_range * min_range;
  const double hi2 = max_range * max_range;
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const ScanPoint& p = scan.points[i];
    const double r2 = double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z;
    mask[i] = r2 >= lo2 && r2 <= hi2;
  }
  return mask;
}

}  // namespace stlio
