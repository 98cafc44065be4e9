#pragma once
// The instants k·Δ, k = 0, 1, 2, … at which a run writes a frame, a checkpoint or an analysis, and
// how a reader finds in a run's rows the one taken for each instant. A run takes it at the end of
// the first step that reaches k·Δ, so less than a step late, by an amount that differs between
// runs once their adaptive steps part (two seeds of a scene, say).

#include <cstddef>
#include <map>
#include <vector>

namespace grt {

/// Instants at multiples of interval_s: due() once the run reaches the next multiple after the
/// last one taken. Restarted runs keep the same instants, as they depend on time only.
class Cadence {
 public:
  Cadence(double interval_s, double start_s) : interval_s_(interval_s) { advance_past(start_s); }
  bool enabled() const { return interval_s_ > 0.0; }
  bool due(double time_s) const { return enabled() && time_s >= next_s_ * (1.0 - 1e-12); }
  void advance_past(double time_s);

 private:
  double interval_s_;
  double next_s_ = 0.0;
};

/// The instants k (of k·interval_s) at which time_s has a row, each with the row taken for it:
/// the first whose time is at or after k·interval_s and before (k + 1)·interval_s. A row after
/// the first of its instant (an interrupted run's continuation analyses the state it starts from,
/// off the cadence) is taken for none, and so is one whose time no run has: not finite, negative,
/// or 2^53 intervals or more (where instants are no longer whole numbers of a double). As many
/// entries as rows at most, whatever the times.
std::map<std::size_t, std::size_t> rows_at_instants(const std::vector<double>& time_s, double interval_s);

}  // namespace grt
