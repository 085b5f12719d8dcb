#pragma once
// Point label values of stlio's outputs and of the simulator's ground truth.
#include <cstdint>

namespace stlio::eval {

// /stlio/labels `label` field (DESIGN.md, Outputs).
enum class OutputLabel : uint8_t { kStatic = 0, kDynamic = 1, kUnreliable = 2, kFiltered = 3 };
inline constexpr int kOutputLabelCount = 4;

// /gt/labels `label` field: 0 static, 1 dynamic, 3 no return. Indexed 0, 1, 2 in the counts.
enum class GtLabel : uint8_t { kStatic = 0, kDynamic = 1, kFiltered = 3 };
inline constexpr int kGtClassCount = 3;  // static, dynamic, filtered

}  // namespace stlio::eval
