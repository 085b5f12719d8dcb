#pragma once
// Per-point labels of the output contract (DESIGN.md), shared by the estimator's output and the
// simulator's ground truth (where a non-return is FILTERED).
#include <cstdint>

namespace stlio {

enum PointLabel : uint8_t { kStatic = 0, kDynamic = 1, kUnreliable = 2, kFiltered = 3 };

}  // namespace stlio
