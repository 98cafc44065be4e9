#include "solver/io/cadence.hpp"

#include <cmath>

namespace grt {
namespace {

/// The instant k whose interval [k·Δ, (k + 1)·Δ) holds time_s, to the rounding of k·Δ.
std::size_t instant_of(double time_s, double interval_s) {
  return std::size_t(std::floor(time_s / interval_s * (1.0 + 1e-12)));
}

}  // namespace

void Cadence::advance_past(double time_s) {
  if (enabled()) next_s_ = interval_s_ * double(instant_of(time_s, interval_s_) + 1);
}

std::vector<std::ptrdiff_t> rows_at_instants(const std::vector<double>& time_s, double interval_s) {
  std::vector<std::ptrdiff_t> rows;
  for (std::size_t r = 0; r < time_s.size(); ++r) {
    const std::size_t k = instant_of(time_s[r], interval_s);
    if (k >= rows.size()) rows.resize(k + 1, -1);
    if (rows[k] < 0) rows[k] = std::ptrdiff_t(r);
  }
  return rows;
}

}  // namespace grt
