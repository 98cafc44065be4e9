#include "solver/model/contact_problem.hpp"

#include <stdexcept>
#include <string>

#include "kernels/execution_spaces.hpp"
#include "solver/model/host_copy.hpp"

namespace grt {
namespace {

template <class T, class View>
std::vector<T> first_rows(const View& view, int rows) {
  std::vector<T> all = to_host_rows<T>(view);
  const std::size_t width = view.extent(0) > 0 ? all.size() / view.extent(0) : 1;
  all.resize(std::size_t(rows) * width);
  return all;
}

/// The key, owned and incident CSR views of a contact list in key order over `grain_count`
/// grains, on the host, as detect_contacts builds them.
template <class HostContacts>
void index_contacts(HostContacts& k, int grain_count) {
  std::vector<int> incident_count(std::size_t(grain_count), 0);
  for (int c = 0; c < k.count; ++c) {
    k.key(c) = contact_key(k.first(c), k.second(c));
    ++incident_count[std::size_t(k.first(c))];
    if (!is_wall(k.second(c))) ++incident_count[std::size_t(k.second(c))];
    k.owned_offset(k.first(c) + 1) = c + 1;
  }
  for (int g = 0; g < grain_count; ++g) {
    k.owned_offset(g + 1) = std::max(k.owned_offset(g + 1), k.owned_offset(g));
    k.incident_offset(g + 1) = k.incident_offset(g) + incident_count[std::size_t(g)];
  }
  std::vector<int> filled(std::size_t(grain_count), 0);
  for (int c = 0; c < k.count; ++c) {  // increasing c: each grain's list in contact order
    const int i = k.first(c), j = k.second(c);
    k.incident(k.incident_offset(i) + filled[std::size_t(i)]++) = c;
    if (!is_wall(j)) k.incident(k.incident_offset(j) + filled[std::size_t(j)]++) = -1 - c;
  }
}

void require_key_order(const ContactProblem& p) {
  for (std::size_t c = 1; c < p.contact_count(); ++c)
    if (contact_key(p.first[c - 1], p.second[c - 1]) >= contact_key(p.first[c], p.second[c]))
      throw std::invalid_argument("contact problem: contact " + std::to_string(c) +
                                  " is not after the one before it in key order");
}

}  // namespace

const char* scheme_name(ProjectionScheme scheme) {
  switch (scheme) {
    case ProjectionScheme::jacobi:
      return "jacobi";
    case ProjectionScheme::apgd:
      return "apgd";
    case ProjectionScheme::coloured_gauss_seidel:
      break;
  }
  return "gauss_seidel";
}

ProjectionScheme scheme_of(const std::string& name) {
  for (const ProjectionScheme s :
       {ProjectionScheme::apgd, ProjectionScheme::coloured_gauss_seidel, ProjectionScheme::jacobi})
    if (name == scheme_name(s)) return s;
  throw std::invalid_argument("contact problem: unknown scheme \"" + name + "\"");
}

ProjectionSettings settings_of(const ContactProblem& p) {
  ProjectionSettings s;
  s.scheme = scheme_of(p.scheme);
  s.dt_s = p.dt_s;
  s.overlap_recovery = p.overlap_recovery;
  s.max_recovery_speed_mps = p.max_recovery_speed_mps;
  s.overlap_slop_m = p.overlap_slop_m;
  s.residual_tolerance_m = p.residual_tolerance_m;
  s.max_iterations = p.max_iterations;
  s.impact_tolerance_m = p.impact_tolerance_m;
  s.impact_max_iterations = p.impact_max_iterations;
  s.jacobi_relaxation = p.jacobi_relaxation;
  s.gauss_seidel_relaxation = p.gauss_seidel_relaxation;
  s.colour_order_seed = p.step;
  return s;
}

template <class ExecSpace>
ContactProblem contact_problem_of(const Contacts<typename ExecSpace::memory_space>& contacts,
                                  const Grains<typename ExecSpace::memory_space>& grains,
                                  const typename Grains<typename ExecSpace::memory_space>::Vector& free_velocity_mps,
                                  const WarmStart<typename ExecSpace::memory_space>& warm_start,
                                  const ProjectionSettings& settings) {
  ContactProblem p;
  p.dt_s = settings.dt_s;
  p.overlap_recovery = settings.overlap_recovery;
  p.max_recovery_speed_mps = settings.max_recovery_speed_mps;
  p.overlap_slop_m = settings.overlap_slop_m;
  p.residual_tolerance_m = settings.residual_tolerance_m;
  p.impact_tolerance_m = settings.impact_tolerance_m;
  p.max_iterations = settings.max_iterations;
  p.impact_max_iterations = settings.impact_max_iterations;
  p.scheme = scheme_name(settings.scheme);
  p.jacobi_relaxation = settings.jacobi_relaxation;
  p.gauss_seidel_relaxation = settings.gauss_seidel_relaxation;

  p.position_m = to_host_rows<double>(grains.position_m);
  p.diameter_m = to_host_rows<double>(grains.diameter_m);
  p.inv_mass_per_kg = to_host_rows<double>(grains.inv_mass_per_kg);
  p.free_velocity_mps = to_host_rows<double>(free_velocity_mps);
  const int m = contacts.count;
  p.first = first_rows<std::int32_t>(contacts.first, m);
  p.second = first_rows<std::int32_t>(contacts.second, m);
  p.normal = first_rows<double>(contacts.normal, m);
  p.gap_m = first_rows<double>(contacts.gap_m, m);
  p.inv_mass_sum_per_kg = first_rows<double>(contacts.inv_mass_sum_per_kg, m);
  p.warm_start_Ns = first_rows<double>(warm_start.impulse_Ns, m);
  if (warm_start.colour.extent(0) > 0) p.start_colour = first_rows<std::int32_t>(warm_start.colour, m);

  const TargetGap target_gap(settings);
  p.target_gap_m.resize(std::size_t(m));
  p.free_rate_mps.resize(std::size_t(m));
  for (std::size_t c = 0; c < std::size_t(m); ++c) {
    const std::size_t i = std::size_t(p.first[c]);
    double ux = p.free_velocity_mps[2 * i], uy = p.free_velocity_mps[2 * i + 1];
    if (!is_wall(p.second[c])) {
      const std::size_t j = std::size_t(p.second[c]);
      ux -= p.free_velocity_mps[2 * j], uy -= p.free_velocity_mps[2 * j + 1];
    }
    p.target_gap_m[c] = target_gap(p.gap_m[c]);
    p.free_rate_mps[c] = p.target_gap_m[c] / settings.dt_s + p.normal[2 * c] * ux + p.normal[2 * c + 1] * uy;
  }
  return p;
}

template <class ExecSpace>
void record_solution(ContactProblem& p, const ImpulseView<typename ExecSpace::memory_space>& impulse_Ns,
                     const typename Grains<typename ExecSpace::memory_space>::Vector& velocity_mps,
                     const ProjectionReport& report) {
  const std::size_t m = p.contact_count();
  p.solution_Ns = first_rows<double>(impulse_Ns, int(m));
  const std::vector<double> v = to_host_rows<double>(velocity_mps);
  p.solution_rate_mps.resize(m);
  for (std::size_t c = 0; c < m; ++c) {
    const std::size_t i = std::size_t(p.first[c]);
    double ux = v[2 * i], uy = v[2 * i + 1];
    if (!is_wall(p.second[c])) {
      const std::size_t j = std::size_t(p.second[c]);
      ux -= v[2 * j], uy -= v[2 * j + 1];
    }
    p.solution_rate_mps[c] = p.target_gap_m[c] / p.dt_s + p.normal[2 * c] * ux + p.normal[2 * c + 1] * uy;
  }
  p.iterations = report.iterations;
  p.residual_m = report.residual_m;
  p.max_gap_violation_m = report.max_gap_violation_m;
}

template <class ExecSpace>
DeviceContactProblem<typename ExecSpace::memory_space> to_device(const ContactProblem& p) {
  using Mem = typename ExecSpace::memory_space;
  p.validate();
  require_key_order(p);
  const int n = int(p.grain_count()), m = int(p.contact_count());
  DeviceContactProblem<Mem> d;
  d.position_m = typename Grains<Mem>::Vector("problem_position", n);
  d.free_velocity_mps = typename Grains<Mem>::Vector("problem_free_velocity", n);
  d.inv_mass_per_kg = typename Grains<Mem>::Scalar("problem_inv_mass", n);
  d.warm_start.impulse_Ns = ImpulseView<Mem>("problem_warm_start", m);
  from_host_rows(d.position_m, p.position_m);
  from_host_rows(d.free_velocity_mps, p.free_velocity_mps);
  from_host_rows(d.inv_mass_per_kg, p.inv_mass_per_kg);
  from_host_rows(d.warm_start.impulse_Ns, p.warm_start_Ns);
  if (!p.start_colour.empty()) {
    d.warm_start.colour = Kokkos::View<int*, Mem>("problem_start_colour", m);
    from_host_rows(d.warm_start.colour, p.start_colour);
  }

  Contacts<Mem>& k = d.contacts;
  k.count = m;
  k.incident_count = 0;
  for (const std::int32_t j : p.second) k.incident_count += is_wall(j) ? 1 : 2;
  k.first = typename Contacts<Mem>::IndexView("problem_first", m);
  k.second = typename Contacts<Mem>::IndexView("problem_second", m);
  k.key = typename Contacts<Mem>::KeyView("problem_key", m);
  k.normal = typename Contacts<Mem>::Vector("problem_normal", m);
  k.gap_m = typename Contacts<Mem>::Scalar("problem_gap", m);
  k.inv_mass_sum_per_kg = typename Contacts<Mem>::Scalar("problem_inv_mass_sum", m);
  k.owned_offset = typename Contacts<Mem>::IndexView("problem_owned_offset", n + 1);
  k.incident_offset = typename Contacts<Mem>::IndexView("problem_incident_offset", n + 1);
  k.incident = typename Contacts<Mem>::IndexView("problem_incident", k.incident_count);
  from_host_rows(k.first, p.first);
  from_host_rows(k.second, p.second);
  from_host_rows(k.normal, p.normal);
  from_host_rows(k.gap_m, p.gap_m);
  from_host_rows(k.inv_mass_sum_per_kg, p.inv_mass_sum_per_kg);
  struct HostIndex {
    int count;
    typename Contacts<Mem>::IndexView::HostMirror first, second, owned_offset, incident_offset, incident;
    typename Contacts<Mem>::KeyView::HostMirror key;
  } host{m,
         Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), k.first),
         Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), k.second),
         Kokkos::create_mirror_view(k.owned_offset),
         Kokkos::create_mirror_view(k.incident_offset),
         Kokkos::create_mirror_view(k.incident),
         Kokkos::create_mirror_view(k.key)};
  Kokkos::deep_copy(host.owned_offset, 0);
  Kokkos::deep_copy(host.incident_offset, 0);
  index_contacts(host, n);
  Kokkos::deep_copy(k.key, host.key);
  Kokkos::deep_copy(k.owned_offset, host.owned_offset);
  Kokkos::deep_copy(k.incident_offset, host.incident_offset);
  Kokkos::deep_copy(k.incident, host.incident);

  d.settings = settings_of(p);
  return d;
}

template <class ExecSpace>
ProjectionReport solve_from_warm_start(const DeviceContactProblem<typename ExecSpace::memory_space>& problem,
                                       const ProjectionSettings& settings,
                                       ImpulseView<typename ExecSpace::memory_space>& impulse_Ns,
                                       typename Grains<typename ExecSpace::memory_space>::Vector& velocity_mps,
                                       ContactSolverWorkspace<typename ExecSpace::memory_space>& workspace) {
  const int m = problem.contacts.count, n = int(problem.free_velocity_mps.extent(0));
  detail::reserve_entries(impulse_Ns, m, "problem_impulse");
  detail::reserve_entries(velocity_mps, n, "problem_velocity");
  detail::copy_rows(impulse_Ns, problem.warm_start.impulse_Ns, m);
  workspace.sweeps.start_colour = problem.warm_start.colour;
  return solve_contacts<ExecSpace>(problem.contacts, problem.inv_mass_per_kg, problem.free_velocity_mps, impulse_Ns,
                                   velocity_mps, settings, workspace);
}

#define GRT_INSTANTIATE(Space)                                                                                        \
  template ContactProblem contact_problem_of<Space>(                                                                  \
      const Contacts<Space::memory_space>&, const Grains<Space::memory_space>&,                                       \
      const Grains<Space::memory_space>::Vector&, const WarmStart<Space::memory_space>&, const ProjectionSettings&);  \
  template void record_solution<Space>(ContactProblem&, const ImpulseView<Space::memory_space>&,                      \
                                       const Grains<Space::memory_space>::Vector&, const ProjectionReport&);          \
  template DeviceContactProblem<Space::memory_space> to_device<Space>(const ContactProblem&);                         \
  template ProjectionReport solve_from_warm_start<Space>(                                                             \
      const DeviceContactProblem<Space::memory_space>&, const ProjectionSettings&, ImpulseView<Space::memory_space>&, \
      Grains<Space::memory_space>::Vector&, ContactSolverWorkspace<Space::memory_space>&);
GRT_FOR_EACH_EXECUTION_SPACE(GRT_INSTANTIATE)
#undef GRT_INSTANTIATE

}  // namespace grt
