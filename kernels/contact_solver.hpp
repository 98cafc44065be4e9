#pragma once
// The contact solve of a step by the scheme its settings name: the projected sweeps
// (kernels/contact_projection.hpp: Jacobi, coloured Gauss–Seidel) or APGD
// (kernels/contact_apgd.hpp), each with the workspace it keeps from step to step. Friction
// (kernels/contact_friction.hpp) is solved by APGD only: the sweeps are frictionless.

#include <Kokkos_Core.hpp>

#include <stdexcept>

#include "kernels/contact_apgd.hpp"
#include "kernels/contact_detection.hpp"
#include "kernels/contact_friction.hpp"
#include "kernels/contact_projection.hpp"
#include "kernels/grains.hpp"

namespace grt {

template <class MemorySpace>
struct ContactSolverWorkspace {
  ProjectionWorkspace<MemorySpace> sweeps;
  ApgdWorkspace<MemorySpace> apgd;
};

/// project_contacts or project_contacts_apgd, as settings.scheme says (same arguments and report);
/// `friction` enabled needs APGD (std::invalid_argument otherwise).
template <class ExecSpace>
ProjectionReport solve_contacts(const Contacts<typename ExecSpace::memory_space>& contacts,
                                const typename Grains<typename ExecSpace::memory_space>::Scalar& inv_mass_per_kg,
                                const typename Grains<typename ExecSpace::memory_space>::Vector& free_velocity_mps,
                                const ImpulseView<typename ExecSpace::memory_space>& impulse_Ns,
                                const typename Grains<typename ExecSpace::memory_space>::Vector& velocity_mps,
                                const ProjectionSettings& settings,
                                ContactSolverWorkspace<typename ExecSpace::memory_space>& workspace,
                                const ContactFriction<typename ExecSpace::memory_space>& friction = {}) {
  if (settings.scheme == ProjectionScheme::apgd)
    return project_contacts_apgd<ExecSpace>(contacts, inv_mass_per_kg, free_velocity_mps, impulse_Ns, velocity_mps,
                                            settings, workspace.apgd, friction);
  if (friction.enabled())
    throw std::invalid_argument("friction needs the APGD contact solver; the sweeps are frictionless");
  return project_contacts<ExecSpace>(contacts, inv_mass_per_kg, free_velocity_mps, impulse_Ns, velocity_mps, settings,
                                     workspace.sweeps);
}

}  // namespace grt
