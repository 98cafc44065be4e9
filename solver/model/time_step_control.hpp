#pragma once
// The time step: fixed, or adaptive — bounded by the largest displacement per step (a fraction
// s of the smallest diameter) at a speed extrapolated by the step's own growth of the fastest
// grain's (v_after² / v_before when it grew: a speed that grew tenfold in a step, as in a stiff
// gas coupling, is taken to grow tenfold again). With time.step_limit = "closing_speed" the
// speed is half the largest closing speed of grains within reach of each other or of a wall
// (kernels/closing_speed.hpp), so that no pair closes more than 2s in a step, the alert distance
// of contact detection; the fastest grain then only has to keep grains beyond reach from closing
// their gap, far_gap_m; after a step in which the fastest grain's speed grew by more than 5 %
// (a stiff gas coupling), whose velocities the next step will not keep, the next step takes the
// fastest grain's limit. With "fastest_grain" it is the fastest grain's speed. Further bounds:
// [dt_min, dt_max], a growth of
// at most 25 % per step (so a sudden acceleration is caught before it overshoots), and no growth
// after a step
// whose contact solve stopped at its cap leaving overlaps beyond time.growth_max_violation_d.
// A cap that left less does not hold the step: in deep piles nearly every solve stops at the cap
// (the paper's 1e5 grains: all of them), and a step that could never grow back after the fastest
// grain slowed would follow the lowest displacement limit of the run, not the present one. It
// also says when a limit holds the step at dt_min: a run held there for time.max_steps_at_dt_min
// steps in a row has collapsed (Simulation stops it).

#include <string>
#include <utility>

#include "solver/scene/scene.hpp"

namespace grt {

/// The step to take next and, if a limit holds it at time.dt_min_s below time.dt_max_s, which.
struct NextStep {
  double dt_s = 0.0;
  std::string held_at_dt_min_by;  ///< empty unless held at the floor: then the limit, for a message
};

/// What the step's contact solve says about growing the next one.
struct ContactSolveSummary {
  bool converged = true;         ///< reached contacts.tolerance_d
  double gap_violation_m = 0.0;  ///< largest overlap beyond its target that the step makes
};

class TimeStepControl {
 public:
  /// far_gap_m: the smallest gap between grains, or a grain and a wall, beyond the reach of the
  /// closing speed (kernels/closing_speed.hpp; unused with the fastest-grain limit).
  TimeStepControl(const Scene::Time& time, double min_diameter_m, double far_gap_m);

  /// The speeds of the fastest grain before and after a step, and the largest closing speed after it.
  struct Speeds {
    double before_mps = 0.0, after_mps = 0.0;
    double closing_after_mps = 0.0;
  };
  /// Whether next_step reads Speeds::closing_after_mps.
  bool uses_closing_speed() const;
  /// The step to take next after a step of dt_s that took the fastest grain's speed from
  /// speeds.before_mps to speeds.after_mps.
  NextStep next_step(double dt_s, const Speeds& speeds, const ContactSolveSummary& contacts) const;
  /// The first step of a run from rest.
  static double first_dt_s(const Scene::Time& time);

 private:
  Scene::Time time_;
  double min_diameter_m_;
  double max_displacement_m_;
  double far_gap_m_;
  double growth_max_violation_m_;

  /// The longest step the speeds allow (s), and for a message what holds it.
  std::pair<double, std::string> displacement_limit_s(const Speeds& speeds, double growth) const;
};

}  // namespace grt
