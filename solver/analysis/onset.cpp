#include "solver/analysis/onset.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace grt {

double interface_roughness_m(const double* height_m, std::size_t columns) {
  double mean_m = 0.0;
  for (std::size_t i = 0; i < columns; ++i) mean_m += height_m[i];
  mean_m /= double(columns);
  double square_sum_m2 = 0.0;
  for (std::size_t i = 0; i < columns; ++i) square_sum_m2 += (height_m[i] - mean_m) * (height_m[i] - mean_m);
  return std::sqrt(square_sum_m2 / double(columns));
}

double onset_time_s(const std::vector<double>& time_s, const std::vector<double>& interface_height_m,
                    std::size_t columns, double amplitude_m) {
  if (columns < 3) throw std::invalid_argument("onset: " + std::to_string(columns) + " columns; needs 3 or more");
  if (interface_height_m.size() != time_s.size() * columns)
    throw std::invalid_argument("onset: " + std::to_string(interface_height_m.size()) + " interface heights for " +
                                std::to_string(time_s.size()) + " frames of " + std::to_string(columns) + " columns");
  for (std::size_t f = 0; f < time_s.size(); ++f)
    if (interface_roughness_m(&interface_height_m[f * columns + 1], columns - 2) >= amplitude_m) return time_s[f];
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace grt
