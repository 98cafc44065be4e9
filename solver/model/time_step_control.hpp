#pragma once
// The time step: fixed, or adaptive — bounded by the largest grain displacement per step (a
// fraction of the smallest diameter) at the fastest grain's speed extrapolated by the step's
// own growth of it (v_after² / v_before when it grew: a speed that grew tenfold in a step, as in
// a stiff gas coupling, is taken to grow tenfold again), by [dt_min, dt_max], by a growth of
// at most 25 % per step (so a sudden acceleration is caught before it overshoots), and no growth
// after a step
// whose contact solve stopped at its cap leaving overlaps beyond time.growth_max_violation_d.
// A cap that left less does not hold the step: in deep piles nearly every solve stops at the cap
// (the paper's 1e5 grains: all of them), and a step that could never grow back after the fastest
// grain slowed would follow the lowest displacement limit of the run, not the present one. It
// also says when a limit holds the step at dt_min: a run held there for time.max_steps_at_dt_min
// steps in a row has collapsed (Simulation stops it).

#include <string>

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
  TimeStepControl(const Scene::Time& time, double min_diameter_m);

  /// The speeds of the fastest grain before and after a step.
  struct Speeds {
    double before_mps = 0.0, after_mps = 0.0;
  };
  /// The step to take next after a step of dt_s that took the fastest grain's speed from
  /// speeds.before_mps to speeds.after_mps.
  NextStep next_step(double dt_s, const Speeds& speeds, const ContactSolveSummary& contacts) const;
  /// The first step of a run from rest.
  double first_dt_s() const;

 private:
  Scene::Time time_;
  double min_diameter_m_;
  double max_displacement_m_;
  double growth_max_violation_m_;
};

}  // namespace grt
