#include "solver/model/phase_timer.hpp"

#include <cstdio>

namespace grt {

PhaseTimer::PhaseTimer(const std::vector<std::string>& names) {
  for (const auto& name : names) phases_.push_back({name, 0.0, 0});
}

PhaseTimer::Phase& PhaseTimer::phase(const std::string& name) {
  for (auto& p : phases_)
    if (p.name == name) return p;
  phases_.push_back({name, 0.0, 0});
  return phases_.back();
}

double PhaseTimer::total_seconds() const {
  double total = 0.0;
  for (const auto& p : phases_) total += p.seconds;
  return total;
}

double PhaseTimer::seconds(const std::string& name) const {
  for (const auto& p : phases_)
    if (p.name == name) return p.seconds;
  return 0.0;
}

std::string PhaseTimer::report() const {
  const double total = total_seconds();
  std::string out = "phase                 seconds   share      calls   us/call\n";
  char line[128];
  for (const auto& p : phases_) {
    std::snprintf(line, sizeof line, "%-18s %10.3f %7.1f%% %10ld %9.1f\n", p.name.c_str(), p.seconds,
                  total > 0 ? 100.0 * p.seconds / total : 0.0, p.calls, p.calls ? 1e6 * p.seconds / p.calls : 0.0);
    out += line;
  }
  std::snprintf(line, sizeof line, "%-18s %10.3f\n", "total", total);
  return out + line;
}

}  // namespace grt
