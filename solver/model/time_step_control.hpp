#pragma once
// The time step: fixed, or adaptive — bounded by the largest grain displacement per step (a
// fraction of the smallest diameter), by [dt_min, dt_max], by a growth of at most 25 % per
// step (so a sudden acceleration is caught before it overshoots), and no growth after a step
// whose contact solve did not converge. It also says when a limit holds the step at dt_min:
// a run held there for time.max_steps_at_dt_min steps in a row has collapsed (Simulation stops it).

#include <string>

#include "solver/scene/scene.hpp"

namespace grt {

/// The step to take next and, if a limit holds it at time.dt_min_s below time.dt_max_s, which.
struct NextStep {
  double dt_s = 0.0;
  std::string held_at_dt_min_by;  ///< empty unless held at the floor: then the limit, for a message
};

class TimeStepControl {
 public:
  TimeStepControl(const Scene::Time& time, double min_diameter_m);

  /// The step to take next after a step of dt_s that left the grains at `max_speed_mps`.
  NextStep next_step(double dt_s, double max_speed_mps, bool contacts_converged) const;
  /// The first step of a run from rest.
  double first_dt_s() const;

 private:
  Scene::Time time_;
  double min_diameter_m_;
  double max_displacement_m_;
};

}  // namespace grt
