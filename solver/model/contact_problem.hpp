#pragma once
// A step's contact problem between the device and its file form (solver/io/contact_problem_file):
// captured around a solve (ContactStage::project), and put back on a device as the same
// Contacts, masses, free velocities, warm start and settings, so that a solver run on it repeats
// the run's solve bit for bit (grt-bench-contacts --problem).

#include <Kokkos_Core.hpp>

#include "kernels/contact_detection.hpp"
#include "kernels/contact_projection.hpp"
#include "kernels/contact_solver.hpp"
#include "kernels/grains.hpp"
#include "solver/io/contact_problem_file.hpp"

namespace grt {

/// The warm start of a solve: impulses, and the colouring Gauss–Seidel starts from (an empty
/// View where there is none; ProjectionWorkspace::start_colour).
template <class MemorySpace>
struct WarmStart {
  ImpulseView<MemorySpace> impulse_Ns;
  Kokkos::View<int*, MemorySpace> colour;
};

/// The problem before a solve: grains (positions, diameters, inverse masses; grain_number is
/// left for the caller, who knows it), the contacts, the free velocities, the warm start and the
/// settings; the solution's fields are filled by record_solution.
template <class ExecSpace>
ContactProblem contact_problem_of(const Contacts<typename ExecSpace::memory_space>& contacts,
                                  const Grains<typename ExecSpace::memory_space>& grains,
                                  const typename Grains<typename ExecSpace::memory_space>::Vector& free_velocity_mps,
                                  const WarmStart<typename ExecSpace::memory_space>& warm_start,
                                  const ProjectionSettings& settings);

/// The solve's impulses, the rates r = Dλ + b they leave (from the velocities the solve
/// returned) and its report, into `problem`.
template <class ExecSpace>
void record_solution(ContactProblem& problem, const ImpulseView<typename ExecSpace::memory_space>& impulse_Ns,
                     const typename Grains<typename ExecSpace::memory_space>::Vector& velocity_mps,
                     const ProjectionReport& report);

/// A contact problem on a device, as the solvers take it.
template <class MemorySpace>
struct DeviceContactProblem {
  Contacts<MemorySpace> contacts;
  typename Grains<MemorySpace>::Vector position_m, free_velocity_mps;
  typename Grains<MemorySpace>::Scalar inv_mass_per_kg;
  WarmStart<MemorySpace> warm_start;
  ProjectionSettings settings;  ///< the run's, the colour order seeded with the step
};

/// The settings the problem's solve ran with, its colour order seeded with the step.
ProjectionSettings settings_of(const ContactProblem& problem);

/// `problem` on the device: the contact record with its keys and both CSR views rebuilt as
/// detection builds them.
template <class ExecSpace>
DeviceContactProblem<typename ExecSpace::memory_space> to_device(const ContactProblem& problem);

/// Solves `problem` with `settings` from its warm start (impulses and colouring), into
/// `impulse_Ns` and `velocity_mps` (allocated here if they are too short).
template <class ExecSpace>
ProjectionReport solve_from_warm_start(const DeviceContactProblem<typename ExecSpace::memory_space>& problem,
                                       const ProjectionSettings& settings,
                                       ImpulseView<typename ExecSpace::memory_space>& impulse_Ns,
                                       typename Grains<typename ExecSpace::memory_space>::Vector& velocity_mps,
                                       ContactSolverWorkspace<typename ExecSpace::memory_space>& workspace);

/// The scheme's name in a contact problem file and in scenes: "apgd", "gauss_seidel", "jacobi".
const char* scheme_name(ProjectionScheme scheme);
/// The scheme of a name; throws std::invalid_argument for another.
ProjectionScheme scheme_of(const std::string& name);

}  // namespace grt
