#include "solver/analysis/analysis_field.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace grt {

void AnalysisField::validate() const {
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument("analysis field (" + std::to_string(nx) + " × " + std::to_string(ny) +
                                " nodes): " + why);
  };
  if (nx < 2 || ny < 1) fail("needs at least 2 columns and 1 row");
  if (!(dx_m > 0.0 && std::isfinite(dx_m) && dy_m > 0.0 && std::isfinite(dy_m)))
    fail("node spacings must be positive and finite");
  if (values.size() != std::size_t(nx) * std::size_t(ny))
    fail("holds " + std::to_string(values.size()) + " values, expected nx·ny");
  for (std::size_t n = 0; n < values.size(); ++n)
    if (!std::isfinite(values[n]))
      fail("non-finite value at row " + std::to_string(n / nx) + ", column " + std::to_string(n % nx));
}

}  // namespace grt
