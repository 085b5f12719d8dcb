#pragma once
// Summary statistics of a list of errors, as evo prints them (std is the population deviation),
// and the ratios the accuracy figures are made of.
#include <cstddef>
#include <vector>

namespace stlio::eval {

struct ErrorStats {
  size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;  // mean of the two middle values for an even count
  double std_dev = 0.0;
  double min = 0.0;
  double max = 0.0;
  double sse = 0.0;  // sum of squares
};

// All fields NaN (count 0) for an empty list.
ErrorStats summarise(std::vector<double> values);

// num / den, NaN when den is 0.
double fraction(size_t num, size_t den);
// HA = 2 SA DA / (SA + DA); NaN if either is NaN, 0 when both are 0.
double harmonicAccuracy(double sa, double da);

}  // namespace stlio::eval
