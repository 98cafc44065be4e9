#include "solver/model/time_step_control.hpp"

#include <algorithm>

namespace grt {
namespace {
constexpr double max_growth = 1.25;
}  // namespace

TimeStepControl::TimeStepControl(const Scene::Time& time, double min_diameter_m)
    : time_(time), max_displacement_m_(time.max_displacement_d * min_diameter_m) {}

double TimeStepControl::first_dt_s() const {
  return time_.dt_mode == TimeStepMode::fixed ? time_.dt_s : std::clamp(time_.dt_s, time_.dt_min_s, time_.dt_max_s);
}

double TimeStepControl::next_dt_s(double dt_s, double max_speed_mps, bool contacts_converged) const {
  if (time_.dt_mode == TimeStepMode::fixed) return time_.dt_s;
  // A contact solve stopped by its iteration cap is common in deep piles; it must not let the
  // step grow, but shrinking on it would collapse Δt in every dense packing.
  double next = std::min(time_.dt_max_s, (contacts_converged ? max_growth : 1.0) * dt_s);
  if (max_speed_mps > 0.0) next = std::min(next, max_displacement_m_ / max_speed_mps);
  return std::max(next, time_.dt_min_s);
}

}  // namespace grt
