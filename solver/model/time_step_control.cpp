#include "solver/model/time_step_control.hpp"

#include <algorithm>
#include <cstdio>

namespace grt {
namespace {
constexpr double max_growth = 1.25;
}  // namespace

TimeStepControl::TimeStepControl(const Scene::Time& time, double min_diameter_m)
    : time_(time),
      min_diameter_m_(min_diameter_m),
      max_displacement_m_(time.max_displacement_d * min_diameter_m),
      growth_max_violation_m_(time.growth_max_violation_d * min_diameter_m) {}

double TimeStepControl::first_dt_s() const {
  return time_.dt_mode == TimeStepMode::fixed ? time_.dt_s : std::clamp(time_.dt_s, time_.dt_min_s, time_.dt_max_s);
}

NextStep TimeStepControl::next_step(double dt_s, const Speeds& speeds, const ContactSolveSummary& contacts) const {
  if (time_.dt_mode == TimeStepMode::fixed) return {time_.dt_s, {}};
  const double growth = speeds.before_mps > 0.0 ? std::max(1.0, speeds.after_mps / speeds.before_mps) : 1.0;
  const double max_speed_mps = speeds.after_mps * growth;
  // A contact solve stopped by its cap with large overlaps left must not let the step grow, but
  // shrinking on it would collapse Δt in every dense packing.
  const bool may_grow =
      contacts.converged || (growth_max_violation_m_ > 0.0 && contacts.gap_violation_m <= growth_max_violation_m_);
  const double grown = std::min(time_.dt_max_s, (may_grow ? max_growth : 1.0) * dt_s);
  const double displacement_limit_s = max_speed_mps > 0.0 ? max_displacement_m_ / max_speed_mps : grown;
  const double next = std::max(std::min(grown, displacement_limit_s), time_.dt_min_s);
  // A scene with dt_min_s = dt_max_s asks for that step: no limit holds it there.
  if (next > time_.dt_min_s || time_.dt_min_s >= time_.dt_max_s) return {next, {}};
  if (displacement_limit_s <= time_.dt_min_s) {
    char why[400];
    std::snprintf(why, sizeof why,
                  "the displacement limit: the fastest grain moves at %.3g m/s (its speed grew %.3g-fold in the step; "
                  "taken to grow as much again: %.3g m/s), and time.max_displacement_d = %g of the smallest diameter "
                  "(%.3g m) per step asks for dt = %.3g s",
                  speeds.after_mps, growth, max_speed_mps, time_.max_displacement_d, min_diameter_m_,
                  displacement_limit_s);
    return {next, why};
  }
  if (!may_grow)
    return {next,
            "the contact solve: it stops at contacts.max_iterations leaving overlaps beyond "
            "time.growth_max_violation_d, and the step does not grow after such a step"};
  return {next, {}};  // a step below the floor (a restart with a larger dt_min_s), lifted to it
}

}  // namespace grt
