// The device module (device_session.hpp): Kokkos is started here and only here.

#include "apps/grt-kokkos/device_session.hpp"

#include <Kokkos_Core.hpp>

#include <exception>
#include <optional>

#include "apps/grt-kokkos/runtime.hpp"
#include "solver/model/device_info.hpp"

namespace grt {
namespace {

/// Kokkos initialised for the object's lifetime; throws what Kokkos throws if it cannot start
/// (no usable GPU, say).
class DeviceSession {
 public:
  explicit DeviceSession(std::vector<std::string> kokkos_arguments)
      : arguments_(std::move(kokkos_arguments)), argv_(arguments_), kokkos_(argv_.argc(), argv_.argv()) {}

 private:
  std::vector<std::string> arguments_;
  Argv argv_;
  Kokkos::ScopeGuard kokkos_;
};

/// Kokkos' reason, as one line.
std::string reason_of(const std::exception& error) {
  std::string reason = error.what();
  reason = reason.substr(0, reason.find('\n'));
  return "Kokkos could not start: " + reason;
}

/// Kokkos started for `work`, which returns an exit code; without a device, run's refusal.
template <class Work>
int on_device(const std::vector<std::string>& kokkos_arguments, const Work& work) {
  std::optional<DeviceSession> session;
  try {
    session.emplace(kokkos_arguments);
  } catch (const std::exception& error) {
    return refuse_run_without_device(reason_of(error));
  }
  return work();
}

int run(const std::vector<std::string>& kokkos_arguments, const RunOptions& options) {
  return on_device(kokkos_arguments, [&] { return run_command(options); });
}

int run_many(const std::vector<std::string>& kokkos_arguments, const std::vector<RunOptions>& runs,
             const RunListener& listener) {
  return on_device(kokkos_arguments, [&] {
    for (std::size_t i = 0; i < runs.size(); ++i) {
      listener.started(i);
      const RunOutcome outcome = run_with_outcome(runs[i]);
      listener.finished(i, outcome);
      if (outcome.exit_code > 128) return outcome.exit_code;
    }
    return int(run_ok);
  });
}

build::Info info(const std::vector<std::string>& kokkos_arguments) {
  try {
    const DeviceSession session(kokkos_arguments);
    return build::collect_info();
  } catch (const std::exception& error) {
    return build::without_device(reason_of(error));
  }
}

}  // namespace
}  // namespace grt

extern "C" const grt::DeviceCommands* grt_device_commands() {
  static const grt::DeviceCommands commands{&grt::run, &grt::run_many, &grt::info};
  return &commands;
}
