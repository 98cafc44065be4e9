#pragma once
// The time step: fixed, or adaptive — bounded by the largest grain displacement per step (a
// fraction of the smallest diameter), by [dt_min, dt_max], by a growth of at most 25 % per
// step (so a sudden acceleration is caught before it overshoots), and no growth after a step
// whose contact solve did not converge.

#include "solver/scene/scene.hpp"

namespace grt {

class TimeStepControl {
 public:
  TimeStepControl(const Scene::Time& time, double min_diameter_m);

  /// The step to take next after a step of dt_s that left the grains at `max_speed_mps`.
  double next_dt_s(double dt_s, double max_speed_mps, bool contacts_converged) const;
  /// The first step of a run from rest.
  double first_dt_s() const;

 private:
  Scene::Time time_;
  double max_displacement_m_;
};

}  // namespace grt
