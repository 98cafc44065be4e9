#include "solver/model/time_step_control.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

namespace grt {
namespace {
constexpr double max_growth = 1.25;
// The closing speed presumes that the next step's velocities are this step's. Where the fastest
// grain's speed grew by more than this in the step (a stiff gas coupling; the paper runs' 99.9th
// percentile is 1.011), the next step falls back to the fastest grain's limit.
constexpr double closing_speed_max_growth = 1.05;
}  // namespace

TimeStepControl::TimeStepControl(const Scene::Time& time, double min_diameter_m, double far_gap_m)
    : time_(time),
      min_diameter_m_(min_diameter_m),
      max_displacement_m_(time.max_displacement_d * min_diameter_m),
      far_gap_m_(far_gap_m),
      growth_max_violation_m_(time.growth_max_violation_d * min_diameter_m) {}

double TimeStepControl::first_dt_s(const Scene::Time& time) {
  return time.dt_mode == TimeStepMode::fixed ? time.dt_s : std::clamp(time.dt_s, time.dt_min_s, time.dt_max_s);
}

bool TimeStepControl::uses_closing_speed() const {
  return time_.dt_mode == TimeStepMode::adaptive && time_.step_limit == StepLimit::closing_speed;
}

std::pair<double, std::string> TimeStepControl::displacement_limit_s(const Speeds& speeds, double growth) const {
  constexpr double unlimited = std::numeric_limits<double>::infinity();
  const double fastest_mps = speeds.after_mps * growth;
  char why[400];
  if (!uses_closing_speed() || growth > closing_speed_max_growth) {
    std::snprintf(why, sizeof why,
                  "the displacement limit: the fastest grain moves at %.3g m/s (its speed grew %.3g-fold in the step; "
                  "taken to grow as much again: %.3g m/s), and time.max_displacement_d = %g of the smallest diameter "
                  "(%.3g m) per step",
                  speeds.after_mps, growth, fastest_mps, time_.max_displacement_d, min_diameter_m_);
    return {fastest_mps > 0.0 ? max_displacement_m_ / fastest_mps : unlimited, why};
  }
  // Two grains each moving max_displacement towards the other close 2·max_displacement; grains
  // beyond reach, each moving at the fastest speed, must not close their far gap.
  const double closing_mps = speeds.closing_after_mps * growth;
  const double closing_limit_s = closing_mps > 0.0 ? 2.0 * max_displacement_m_ / closing_mps : unlimited;
  const double far_limit_s = fastest_mps > 0.0 ? 0.5 * far_gap_m_ / fastest_mps : unlimited;
  if (closing_limit_s <= far_limit_s)
    std::snprintf(why, sizeof why,
                  "the displacement limit: grains within reach close at up to %.3g m/s (the fastest grain's speed grew "
                  "%.3g-fold in the step; taken to grow as much again: %.3g m/s), and time.max_displacement_d = %g of "
                  "the smallest diameter (%.3g m) is half the closing allowed per step",
                  speeds.closing_after_mps, growth, closing_mps, time_.max_displacement_d, min_diameter_m_);
  else
    std::snprintf(
        why, sizeof why,
        "the displacement limit: the fastest grain moves at %.3g m/s (taken to grow %.3g-fold: %.3g m/s), and "
        "two grains beyond the reach of the closing speed may close at most their gap of %.3g m per step",
        speeds.after_mps, growth, fastest_mps, far_gap_m_);
  return {std::min(closing_limit_s, far_limit_s), why};
}

NextStep TimeStepControl::next_step(double dt_s, const Speeds& speeds, const ContactSolveSummary& contacts) const {
  if (time_.dt_mode == TimeStepMode::fixed) return {time_.dt_s, {}};
  const double growth = speeds.before_mps > 0.0 ? std::max(1.0, speeds.after_mps / speeds.before_mps) : 1.0;
  // A contact solve stopped by its cap with large overlaps left must not let the step grow, but
  // shrinking on it would collapse Δt in every dense packing.
  const bool may_grow =
      contacts.converged || (growth_max_violation_m_ > 0.0 && contacts.gap_violation_m <= growth_max_violation_m_);
  const double grown = std::min(time_.dt_max_s, (may_grow ? max_growth : 1.0) * dt_s);
  const auto [limit_s, limit_why] = displacement_limit_s(speeds, growth);
  const double next = std::max(std::min(grown, limit_s), time_.dt_min_s);
  // A scene with dt_min_s = dt_max_s asks for that step: no limit holds it there.
  if (next > time_.dt_min_s || time_.dt_min_s >= time_.dt_max_s) return {next, {}};
  if (limit_s <= time_.dt_min_s) {
    char asks[64];
    std::snprintf(asks, sizeof asks, " asks for dt = %.3g s", limit_s);
    return {next, limit_why + asks};
  }
  if (!may_grow)
    return {next,
            "the contact solve: it stops at contacts.max_iterations leaving overlaps beyond "
            "time.growth_max_violation_d, and the step does not grow after such a step"};
  return {next, {}};  // a step below the floor (a restart with a larger dt_min_s), lifted to it
}

}  // namespace grt
