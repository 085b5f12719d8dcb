#include "stlio/eval/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stlio::eval {

ErrorStats summarise(std::vector<double> values) {
  ErrorStats s;
  s.count = values.size();
  if (values.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.rmse = s.mean = s.median = s.std_dev = s.min = s.max = s.sse = nan;
    return s;
  }
  const auto n = static_cast<double>(values.size());
  double sum = 0.0;
  double sum_sq = 0.0;
  for (double v : values) {
    sum += v;
    sum_sq += v * v;
  }
  s.mean = sum / n;
  s.sse = sum_sq;
  s.rmse = std::sqrt(sum_sq / n);
  double var = 0.0;
  for (double v : values) var += (v - s.mean) * (v - s.mean);
  s.std_dev = std::sqrt(var / n);

  std::sort(values.begin(), values.end());
  s.min = values.front();
  s.max = values.back();
  const size_t mid = values.size() / 2;
  s.median = values.size() % 2 == 1 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
  return s;
}

double fraction(size_t num, size_t den) {
  return den > 0 ? static_cast<double>(num) / static_cast<double>(den)
                 : std::numeric_limits<double>::quiet_NaN();
}

double harmonicAccuracy(double sa, double da) {
  if (std::isnan(sa) || std::isnan(da)) return std::numeric_limits<double>::quiet_NaN();
  return sa + da > 0.0 ? 2.0 * sa * da / (sa + da) : 0.0;
}

}  // namespace stlio::eval
