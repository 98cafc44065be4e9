#pragma once
// Wall time per phase of the time step (bins, contacts, smoothing, pressure, ...). Each phase
// is closed with a Kokkos fence so asynchronous backends are charged to the right phase.

#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>

#include <string>
#include <vector>

namespace grt {

class PhaseTimer {
 public:
  struct Phase {
    std::string name;
    double seconds = 0.0;
    long calls = 0;
  };

  PhaseTimer() = default;
  /// Phases listed in report order from the start, so one that never runs reports 0 s.
  explicit PhaseTimer(const std::vector<std::string>& names);

  /// Runs work() and adds its fenced wall time to the phase `name` (created on first use;
  /// phases are reported in the order first used).
  template <class Work>
  void time(const std::string& name, Work&& work) {
    Kokkos::Timer timer;
    work();
    Kokkos::fence();
    Phase& p = phase(name);
    p.seconds += timer.seconds();
    ++p.calls;
  }

  const std::vector<Phase>& phases() const { return phases_; }
  double total_seconds() const;
  /// Seconds of one phase, 0 if it never ran (so a skipped phase visibly costs nothing).
  double seconds(const std::string& name) const;

  /// Table: phase, seconds, share of total, calls, microseconds per call.
  std::string report() const;

 private:
  Phase& phase(const std::string& name);
  std::vector<Phase> phases_;
};

}  // namespace grt
