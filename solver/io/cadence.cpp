#include "solver/io/cadence.hpp"

#include <cmath>

namespace grt {
namespace {

/// The instant k whose interval [k·Δ, (k + 1)·Δ) holds time_s, to the rounding of k·Δ; a double,
/// which any time_s gives (an integer type would not hold the instant of 1e300 s).
double instant_of(double time_s, double interval_s) {
  return std::floor(time_s / interval_s * (1.0 + 1e-12));
}

}  // namespace

void Cadence::advance_past(double time_s) {
  if (enabled()) next_s_ = interval_s_ * (instant_of(time_s, interval_s_) + 1.0);
}

std::map<std::size_t, std::size_t> rows_at_instants(const std::vector<double>& time_s, double interval_s) {
  constexpr double whole_instants = 9007199254740992.0;  // 2^53
  std::map<std::size_t, std::size_t> rows;
  for (std::size_t r = 0; r < time_s.size(); ++r) {
    const double k = instant_of(time_s[r], interval_s);
    if (k >= 0.0 && k < whole_instants) rows.emplace(std::size_t(k), r);  // the first row of its instant
  }
  return rows;
}

}  // namespace grt
