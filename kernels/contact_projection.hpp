#pragma once
// Contact projection (DESIGN.md §1, contact dynamics step 3): frictionless, perfectly inelastic
// Moreau–Jean contact dynamics. Given the free velocities v* (gravity and gas force already in),
// find impulses λ_c ≥ 0 and velocities
//     v_i = v*_i + (1/m_i) Σ_c ±λ_c n_c          (+ where i is the contact's first member)
// such that for every contact, with the relative normal velocity u_c = n_c·(v_i − v_j) (v_j = 0
// for a wall),
//     r_c = g_c⁺/Δt + u_c ≥ 0,   λ_c ≥ 0,   λ_c · r_c = 0.
// The target gap g_c⁺ is the gap g_c itself where the grains are apart (g_c ≥ 0): the contact
// may close, but not overlap, within the step. Where they already overlap (g_c < 0), it is
// overlap_recovery · g_c, with overlap_recovery in (0, 1]: the step removes that fraction of the
// overlap (at first order, x += Δt v), so an overlap is relaxed over several steps instead of
// being pushed apart at once with a large velocity — but at most max_recovery_speed_mps · Δt of
// it. Without that bound the separation rate r |g_c| / Δt a contact asks for grows as the step
// shrinks, and along a column of overlapping grains the rates add up: a packing landing at
// 1 m/s rebounded at 6 m/s, kinetic energy that perfectly inelastic contacts cannot give
// (docs/performance.md); bounded, an overlap's recovery gives at most that speed.
// An overlap of at most overlap_slop_m is held instead (g_c⁺ = 0: it may not deepen, and is not
// pushed out), and of a deeper one only the part beyond the slop is recovered, as Box2D's linear
// slop and ODE's and Bullet's allowed penetration do. The contacts of a resting pile that the
// solve's own residual leaves overlapping by a little then ask for no separation speed; in the
// dry pile such requests, different at every contact and every step, kept the solves going, and
// without them a step takes a fifth fewer iterations there (docs/performance.md).
//
// The sweeps update one contact at a time as λ_c ← max(0, λ_c − ω r_c / w_c), w_c = 1/m_i +
// 1/m_j, which with ω = 1 makes r_c = 0 exactly for that contact (or releases it); ω is a
// relaxation factor per scheme. Two schemes here (a third, APGD, in kernels/contact_apgd.hpp, takes
// the same settings and returns the same report; kernels/contact_solver.hpp picks one):
//   - projected Jacobi: every contact is updated from the previous iterate's velocities, with the
//     relaxation factor ω; then each grain recomputes its velocity by gathering its contacts'
//     impulses (CSR by grain, in increasing contact index). Converges for ω < 2/k when no grain
//     has more than k contacts (Gershgorin bound on the Delassus operator scaled by its diagonal);
//     on dense triangular packings ω = 0.7 still converges from open gaps, but diverges once
//     every contact is closed, where the default 0.5 converges;
//   - coloured Gauss–Seidel: colour by colour (kernels/contact_colouring.hpp), the contacts of a
//     colour in parallel; each writes the velocities of its own grains, which no other contact
//     of the colour touches, so every grain sees its updates in colour order. The sweeps run on
//     a copy of the contacts in colour order (ColourOrderedContacts). With ω ≠ 1 this is
//     projected SOR, which converges for ω in (0, 2) (the Delassus matrix is symmetric positive
//     semi-definite); on dense packings ω ≈ 1.6 takes 3–4 times fewer sweeps than ω = 1.
//     The colouring persists from step to step (contact_colouring.hpp), and so would the order
//     of the colours, and with it the direction of the error a capped solve leaves: resting
//     piles then creep the same way step after step. Over seven piles (StaticPile in
//     tests/test_physics_checks.cpp, default contacts, 40 ms) the largest displacement was
//     0.002–0.059 d̄ with the colours in a fixed order or rotated by one each step, against
//     0.001–0.006 d̄ with a fresh colouring each step, and 0.0015–0.009 d̄ with the kept colouring
//     swept in an order shuffled afresh for each solve (shuffled_colours, seeded with the step
//     number), which is what the sweeps do. Sweeping back and forth (symmetric Gauss–Seidel) was
//     worse still. On a GPU each colour of each sweep is a launch; on a host space the whole
//     solve is one parallel region, the threads meeting at a barrier after each colour
//     (gauss_seidel_sweeps_in_one_region: the same updates in the same order, so the same bits).
// At the end, both recompute the velocities from the impulses by the same gather, so the output
// velocities are a fixed function of the impulses.
//
// Convergence: after each sweep, the natural residual of the complementarity problem in gap
// units, Δt · max_c |min(λ_c w_c / ω, r_c)| (CONTACT_SOLVERS.md): zero exactly at a solution,
// and the distance by which a contact's gap is still wrong, whether it overlaps (r_c < 0) or is
// pushed while opening (λ_c > 0 with r_c > 0). A projected update changes λ_c by exactly
// −min(λ_c, ω r_c / w_c), so the residual is the largest |Δλ_c| w_c Δt / ω of the sweep, taken
// with each contact's residual at its own update. The solve stops once it is at most
// residual_tolerance_m, after max_iterations sweeps, or when it is no longer finite (diverged)
// — unless at max_iterations its residual is still above impact_tolerance_m: an impact (a
// packing landing on a wall, grains raining onto one), whose impulse must cross every row of
// grains, which a capped solve cannot do; stopped there, the rows it did not reach overlap or
// rebound. Such a solve goes on until its residual is at most impact_tolerance_m, or after
// impact_max_iterations sweeps in all (iterations_left).
// It reports the sweeps used, the last residual, the relative impulse change max_c |Δλ_c| /
// max_c max(λ_c^old, λ_c^new) of the last sweep (a diagnostic: on hyperstatic packings, more
// contacts than degrees of freedom, the impulses are not unique and their change stalls long
// after the motion is right; bench/bench_contacts.cpp), and the largest remaining violation
// max_c max(0, −(g_c⁺ + Δt·u_c)) in metres, with the final velocities.
//
// Warm start: warm_start_impulses copies the previous step's impulse of every contact whose key
// is in the previous step's contact list, 0 for new ones (carry_over_by_key). The colouring of
// the Gauss–Seidel sweeps is carried over the same way (ProjectionWorkspace::start_colour).
//
// Deterministic: every max is exact, every sum is a gather in a fixed order, and Gauss–Seidel's
// updates of a grain come in colour order; no floating-point atomics.

#include <Kokkos_Core.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "kernels/contact_colouring.hpp"
#include "kernels/contact_detection.hpp"
#include "kernels/contact_friction.hpp"
#include "kernels/grains.hpp"
#include "kernels/kokkos_compat.hpp"

namespace grt {

enum class ProjectionScheme { jacobi, coloured_gauss_seidel, apgd };  ///< apgd: kernels/contact_apgd.hpp

struct ProjectionSettings {
  ProjectionScheme scheme = ProjectionScheme::coloured_gauss_seidel;
  double dt_s = 0.0;
  double overlap_recovery = 0.2;  ///< fraction of an existing overlap removed per step, in (0, 1]
  /// the separation rate an overlap's recovery may ask for at most (m/s; infinity: no bound)
  double max_recovery_speed_mps = std::numeric_limits<double>::infinity();
  double overlap_slop_m = 0.0;          ///< an overlap up to this is held, not recovered (m)
  double residual_tolerance_m = 1e-12;  ///< on the natural residual of a sweep, in gap units (m)
  int max_iterations = 1000;            ///< sweeps (APGD: iterations) at most
  /// An impact: a solve whose residual at max_iterations is still above impact_tolerance_m goes
  /// on until it is not, up to impact_max_iterations in all (see the top of this header).
  double impact_tolerance_m = std::numeric_limits<double>::infinity();
  int impact_max_iterations = 0;
  double jacobi_relaxation = 0.5;        ///< ω of projected Jacobi
  double gauss_seidel_relaxation = 1.0;  ///< ω of coloured Gauss–Seidel (projected SOR if ≠ 1)
  /// The order of the colours in this solve's Gauss–Seidel sweeps (shuffled_colours); a
  /// simulation passes its step number (see the top of this header).
  std::int64_t colour_order_seed = 0;
};

struct ProjectionReport {
  int iterations = 0;                    ///< sweeps done
  double residual_m = 0.0;               ///< natural residual of the last sweep, in gap units
  double relative_impulse_change = 0.0;  ///< of the last sweep (a diagnostic)
  double max_gap_violation_m = 0.0;      ///< largest max(0, −(g⁺ + Δt·u)) after the solve
  bool converged = false;                ///< the residual reached the tolerance
  /// The work of the solve in applications of the Delassus operator: a pass over the contacts
  /// and a gather over the grains count half each (a sweep of either kind is one).
  double products = 0.0;
};

/// Whether a solve goes on after an iteration that left `report`: not once converged or
/// diverged (Jacobi with too large ω), nor at the cap, unless the residual there says impact.
inline bool iterations_left(const ProjectionReport& report, const ProjectionSettings& settings) {
  if (report.converged || !std::isfinite(report.residual_m)) return false;
  if (report.iterations < settings.max_iterations) return true;
  return report.residual_m > settings.impact_tolerance_m && report.iterations < settings.impact_max_iterations;
}

/// The fields of the contact record that a Gauss–Seidel sweep reads, copied into colour order
/// so that each colour is a contiguous range (in key order, a colour's contacts would be spread
/// over the whole record, a cache line read for each), and the impulses in that order.
template <class MemorySpace>
struct ColourOrderedContacts {
  Kokkos::View<int*, MemorySpace> first, second;
  typename Contacts<MemorySpace>::Vector normal;
  typename Contacts<MemorySpace>::Scalar gap_m, inv_mass_sum_per_kg;
  ImpulseView<MemorySpace> impulse;
};

/// What a solve keeps between steps, so that its Views are reused (Gauss–Seidel only).
template <class MemorySpace>
struct ProjectionWorkspace {
  ContactColouring<MemorySpace> colouring;
  ColourOrderedContacts<MemorySpace> ordered;
  /// The colouring's start (colour_contacts): empty to colour afresh, or a colour or −1 per
  /// contact, e.g. the last solve's colouring.colour carried over by key to this step's contacts.
  typename ContactColouring<MemorySpace>::IndexView start_colour;
};

/// The gap g⁺_c a contact may have at the end of the step (see the top of this header).
struct TargetGap {
  double recovery;            ///< overlap_recovery
  double largest_recovery_m;  ///< max_recovery_speed_mps · Δt
  double slop_m;              ///< overlap_slop_m
  explicit TargetGap(const ProjectionSettings& s)
      : recovery(s.overlap_recovery), largest_recovery_m(s.max_recovery_speed_mps * s.dt_s), slop_m(s.overlap_slop_m) {}
  KOKKOS_INLINE_FUNCTION double operator()(double gap_m) const {
    if (gap_m >= 0.0) return gap_m;
    if (gap_m >= -slop_m) return 0.0;
    return max_of(recovery * (gap_m + slop_m), -largest_recovery_m);
  }
};

/// u_c = n_c·(v_i − v_j), v_j = 0 for a wall; `contacts` is a Contacts or any record with its
/// first, second and normal.
template <class Record, class Velocity>
KOKKOS_INLINE_FUNCTION double normal_velocity_mps(const Record& contacts, const Velocity& velocity, int c) {
  const int i = contacts.first(c), j = contacts.second(c);
  double vx = velocity(i, 0), vy = velocity(i, 1);
  if (!is_wall(j)) vx -= velocity(j, 0), vy -= velocity(j, 1);
  return double(contacts.normal(c, 0)) * vx + double(contacts.normal(c, 1)) * vy;
}

/// The impulse of every contact found by key in `previous` (with `previous_impulse`), 0 for the
/// others (carry_over_by_key), into `impulse`, which grows to the contact count if needed.
template <class ExecSpace>
void warm_start_impulses(const Contacts<typename ExecSpace::memory_space>& previous,
                         const ImpulseView<typename ExecSpace::memory_space>& previous_impulse,
                         const Contacts<typename ExecSpace::memory_space>& contacts,
                         ImpulseView<typename ExecSpace::memory_space>& impulse) {
  carry_over_by_key<ExecSpace>(previous, previous_impulse, contacts, impulse, 0.0, "contact_impulse");
}

/// The momentum Σ_{c ∋ g} ±impulse_c n_c that grain g's contacts give it (N·s), summed in the
/// grain's incidence order.
template <class Mem>
KOKKOS_INLINE_FUNCTION void gather_impulses(const Contacts<Mem>& contacts, const ImpulseView<Mem>& impulse_Ns, int g,
                                            double& px, double& py) {
  px = 0.0, py = 0.0;
  for (int p = contacts.incident_offset(g); p < contacts.incident_offset(g + 1); ++p) {
    const int code = contacts.incident(p);
    const int c = incident_contact(code);
    const double signed_impulse = incident_sign(code) * impulse_Ns(c);
    px += signed_impulse * double(contacts.normal(c, 0));
    py += signed_impulse * double(contacts.normal(c, 1));
  }
}

/// velocity_i = free_velocity_i + inv_mass_i Σ_{c ∋ i} ±impulse_c n_c (gather_impulses).
template <class ExecSpace>
void apply_impulses(const Contacts<typename ExecSpace::memory_space>& contacts,
                    const typename Grains<typename ExecSpace::memory_space>::Scalar& inv_mass_per_kg,
                    const typename Grains<typename ExecSpace::memory_space>::Vector& free_velocity_mps,
                    const ImpulseView<typename ExecSpace::memory_space>& impulse_Ns,
                    const typename Grains<typename ExecSpace::memory_space>::Vector& velocity_mps) {
  auto k = contacts;
  Kokkos::parallel_for(
      "grt::apply_impulses", Kokkos::RangePolicy<ExecSpace>(0, free_velocity_mps.extent(0)),
      KOKKOS_LAMBDA(const int g) {
        double px, py;
        gather_impulses(k, impulse_Ns, g, px, py);
        velocity_mps(g, 0) = Real(double(free_velocity_mps(g, 0)) + double(inv_mass_per_kg(g)) * px);
        velocity_mps(g, 1) = Real(double(free_velocity_mps(g, 1)) + double(inv_mass_per_kg(g)) * py);
      });
}

namespace detail {

/// The maxima of a sweep, from which its residual and relative impulse change follow.
struct SweepChange {
  double largest_change = 0.0;          ///< max |Δλ_c| (N·s)
  double largest_impulse = 0.0;         ///< max max(λ_c^old, λ_c^new) (N·s)
  double largest_correction_mps = 0.0;  ///< max |Δλ_c| w_c / ω: the natural residual in m/s
  void include(const SweepChange& other) {
    largest_change = max_of(largest_change, other.largest_change);
    largest_impulse = max_of(largest_impulse, other.largest_impulse);
    largest_correction_mps = max_of(largest_correction_mps, other.largest_correction_mps);
  }
  double relative() const { return largest_impulse > 0.0 ? largest_change / largest_impulse : 0.0; }
};

/// Folds contact c's update from `old` to `updated` into the maxima of a sweep.
template <class Record>
KOKKOS_INLINE_FUNCTION void track_change(const Record& contacts, int c, double old, double updated, double inv_omega,
                                         double& largest_change, double& largest_impulse, double& largest_correction) {
  const double change = abs_of(updated - old);
  largest_change = max_of(largest_change, change);
  largest_impulse = max_of(largest_impulse, max_of(updated, old));
  largest_correction = max_of(largest_correction, change * double(contacts.inv_mass_sum_per_kg(c)) * inv_omega);
}

/// The projected update of contact c from the current velocities, relaxed by ω; `contacts` is
/// a Contacts or a ColourOrderedContacts.
template <class Record, class Velocity>
KOKKOS_INLINE_FUNCTION double projected_impulse(const Record& contacts, const Velocity& velocity, double impulse, int c,
                                                double inv_dt, const TargetGap& target_gap, double omega) {
  const double residual_mps = target_gap(contacts.gap_m(c)) * inv_dt + normal_velocity_mps(contacts, velocity, c);
  return max_of(0.0, impulse - omega * residual_mps / double(contacts.inv_mass_sum_per_kg(c)));
}

template <class ExecSpace, class Mem>
SweepChange jacobi_sweep(const Contacts<Mem>& contacts, const typename Grains<Mem>::Scalar& inv_mass,
                         const typename Grains<Mem>::Vector& free_velocity, const ImpulseView<Mem>& impulse,
                         const typename Grains<Mem>::Vector& velocity, const ProjectionSettings& settings) {
  const double inv_dt = 1.0 / settings.dt_s;
  const TargetGap target_gap(settings);
  const double omega = settings.jacobi_relaxation, inv_omega = 1.0 / omega;
  SweepChange change;
  Kokkos::parallel_reduce(
      std::string("grt::project_contacts::jacobi"), Kokkos::RangePolicy<ExecSpace>(0, contacts.count),
      KOKKOS_LAMBDA(const int c, double& largest_change, double& largest_impulse, double& largest_correction) {
        const double old = impulse(c);
        const double updated = projected_impulse(contacts, velocity, old, c, inv_dt, target_gap, omega);
        impulse(c) = updated;
        track_change(contacts, c, old, updated, inv_omega, largest_change, largest_impulse, largest_correction);
      },
      Kokkos::Max<double>(change.largest_change), Kokkos::Max<double>(change.largest_impulse),
      Kokkos::Max<double>(change.largest_correction_mps));
  apply_impulses<ExecSpace>(contacts, inv_mass, free_velocity, impulse, velocity);
  return change;
}

/// Copies the contacts into colour order with their impulses (into: true), or the impulses back
/// into key order (into: false); each is a permutation, without conflicting writes.
template <class ExecSpace, class Mem>
void colour_order(const Contacts<Mem>& contacts, const ContactColouring<Mem>& colouring,
                  ColourOrderedContacts<Mem>& ordered, const ImpulseView<Mem>& impulse, bool into) {
  const int count = contacts.count;
  if (into) {
    reserve_entries(ordered.first, count, "ordered_first");
    reserve_entries(ordered.second, count, "ordered_second");
    reserve_entries(ordered.normal, count, "ordered_normal");
    reserve_entries(ordered.gap_m, count, "ordered_gap");
    reserve_entries(ordered.inv_mass_sum_per_kg, count, "ordered_inv_mass_sum");
    reserve_entries(ordered.impulse, count, "ordered_impulse");
  }
  auto by_colour = colouring.colour_contact;
  auto k = contacts;
  auto o = ordered;
  Kokkos::parallel_for(
      "grt::project_contacts::colour_order", Kokkos::RangePolicy<ExecSpace>(0, count), KOKKOS_LAMBDA(const int p) {
        const int c = by_colour(p);
        if (!into) {
          impulse(c) = o.impulse(p);
          return;
        }
        o.first(p) = k.first(c);
        o.second(p) = k.second(c);
        o.normal(p, 0) = k.normal(c, 0);
        o.normal(p, 1) = k.normal(c, 1);
        o.gap_m(p) = k.gap_m(c);
        o.inv_mass_sum_per_kg(p) = k.inv_mass_sum_per_kg(c);
        o.impulse(p) = impulse(c);
      });
}

/// The constants of a Gauss–Seidel update.
struct GaussSeidelConstants {
  double inv_dt;
  TargetGap target_gap;
  double omega, inv_omega;
  explicit GaussSeidelConstants(const ProjectionSettings& s)
      : inv_dt(1.0 / s.dt_s),
        target_gap(s),
        omega(s.gauss_seidel_relaxation),
        inv_omega(1.0 / s.gauss_seidel_relaxation) {}
};

/// The Gauss–Seidel update of contact p (in colour order) from the current velocities, which it
/// corrects; folds the change into the sweep's maxima.
template <class Mem>
KOKKOS_INLINE_FUNCTION void gauss_seidel_update(const ColourOrderedContacts<Mem>& contacts, int p,
                                                const typename Grains<Mem>::Scalar& inv_mass,
                                                const typename Grains<Mem>::Vector& velocity,
                                                const GaussSeidelConstants& k, double& largest_change,
                                                double& largest_impulse, double& largest_correction) {
  const double old = contacts.impulse(p);
  const double updated = projected_impulse(contacts, velocity, old, p, k.inv_dt, k.target_gap, k.omega);
  contacts.impulse(p) = updated;
  const double dx = (updated - old) * double(contacts.normal(p, 0));
  const double dy = (updated - old) * double(contacts.normal(p, 1));
  const int i = contacts.first(p), j = contacts.second(p);
  velocity(i, 0) += Real(double(inv_mass(i)) * dx);
  velocity(i, 1) += Real(double(inv_mass(i)) * dy);
  if (!is_wall(j)) {
    velocity(j, 0) -= Real(double(inv_mass(j)) * dx);
    velocity(j, 1) -= Real(double(inv_mass(j)) * dy);
  }
  track_change(contacts, p, old, updated, k.inv_omega, largest_change, largest_impulse, largest_correction);
}

template <class ExecSpace, class Mem>
SweepChange gauss_seidel_colour(const ColourOrderedContacts<Mem>& contacts, int begin, int end,
                                const typename Grains<Mem>::Scalar& inv_mass,
                                const typename Grains<Mem>::Vector& velocity, const ProjectionSettings& settings) {
  const GaussSeidelConstants k(settings);
  SweepChange change;
  Kokkos::parallel_reduce(
      std::string("grt::project_contacts::gauss_seidel"), Kokkos::RangePolicy<ExecSpace>(begin, end),
      KOKKOS_LAMBDA(const int p, double& largest_change, double& largest_impulse, double& largest_correction) {
        gauss_seidel_update(contacts, p, inv_mass, velocity, k, largest_change, largest_impulse, largest_correction);
      },
      Kokkos::Max<double>(change.largest_change), Kokkos::Max<double>(change.largest_impulse),
      Kokkos::Max<double>(change.largest_correction_mps));
  return change;
}

template <class ExecSpace, class Mem>
SweepChange gauss_seidel_sweep(const ProjectionWorkspace<Mem>& workspace, const std::vector<int>& colour_order,
                               const typename Grains<Mem>::Scalar& inv_mass,
                               const typename Grains<Mem>::Vector& velocity, const ProjectionSettings& settings) {
  const auto& offset = workspace.colouring.colour_offset_host;
  SweepChange change;
  for (const int k : colour_order)
    change.include(
        gauss_seidel_colour<ExecSpace>(workspace.ordered, offset(k), offset(k + 1), inv_mass, velocity, settings));
  return change;
}

/// Enters a sweep's maxima into the report; whether to sweep again.
inline bool record_sweep(ProjectionReport& report, const SweepChange& change, const ProjectionSettings& settings) {
  ++report.iterations;
  report.products += 1.0;
  report.residual_m = change.largest_correction_mps * settings.dt_s;
  report.relative_impulse_change = change.relative();
  report.converged = report.residual_m <= settings.residual_tolerance_m;
  return iterations_left(report, settings);
}

/// Gauss–Seidel sweeps with a launch per colour and sweep: what a GPU runs.
template <class ExecSpace, class Mem>
void gauss_seidel_sweeps_per_colour(const ProjectionWorkspace<Mem>& workspace, const std::vector<int>& colour_order,
                                    const typename Grains<Mem>::Scalar& inv_mass,
                                    const typename Grains<Mem>::Vector& velocity, const ProjectionSettings& settings,
                                    ProjectionReport& report) {
  while (record_sweep(report, gauss_seidel_sweep<ExecSpace>(workspace, colour_order, inv_mass, velocity, settings),
                      settings)) {
  }
}

/// The same sweeps, the same updates in the same order (so the same bits), in one parallel region
/// for a host space: one team of all threads goes colour by colour with a team barrier after each,
/// and after each sweep every thread takes the maxima from the others' and decides alike whether
/// to go on. On two threads a fork and join per colour and sweep (11 × 50 per step) cost as much
/// as the sweeps of a small scene. Host only: it captures host containers by reference.
template <class ExecSpace, class Mem>
void gauss_seidel_sweeps_in_one_region(const ProjectionWorkspace<Mem>& workspace, const std::vector<int>& colour_order,
                                       const typename Grains<Mem>::Scalar& inv_mass,
                                       const typename Grains<Mem>::Vector& velocity, const ProjectionSettings& settings,
                                       ProjectionReport& report) {
  using Policy = Kokkos::TeamPolicy<ExecSpace>;
  const auto& offset = workspace.colouring.colour_offset_host;
  const auto& contacts = workspace.ordered;
  const GaussSeidelConstants constants(settings);
  const int team_size = ExecSpace().concurrency();
  std::vector<SweepChange> by_thread(team_size);
  Kokkos::parallel_for(
      "grt::project_contacts::gauss_seidel_region", Policy(1, team_size),
      [&](const typename Policy::member_type& team) {
        ProjectionReport mine = report;  // every thread copies it before the first barrier
        for (bool again = true; again;) {
          SweepChange change;
          for (const int k : colour_order) {
            Kokkos::parallel_for(Kokkos::TeamThreadRange(team, offset(k), offset(k + 1)), [&](const int p) {
              gauss_seidel_update(contacts, p, inv_mass, velocity, constants, change.largest_change,
                                  change.largest_impulse, change.largest_correction_mps);
            });
            team.team_barrier();
          }
          by_thread[team.team_rank()] = change;
          team.team_barrier();
          SweepChange all;
          for (const SweepChange& other : by_thread) all.include(other);
          again = record_sweep(mine, all, settings);
          team.team_barrier();  // before the next sweep overwrites by_thread
        }
        if (team.team_rank() == 0) report = mine;  // the others copied it sweeps ago
      });
}

template <class ExecSpace, class Mem>
double max_gap_violation_m(const Contacts<Mem>& contacts, const typename Grains<Mem>::Vector& velocity,
                           const ProjectionSettings& settings) {
  const double dt = settings.dt_s;
  const TargetGap target_gap(settings);
  double violation = 0.0;
  Kokkos::parallel_reduce(
      "grt::project_contacts::violation", Kokkos::RangePolicy<ExecSpace>(0, contacts.count),
      KOKKOS_LAMBDA(const int c, double& largest) {
        const double predicted = target_gap(contacts.gap_m(c)) + dt * normal_velocity_mps(contacts, velocity, c);
        largest = max_of(largest, -predicted);
      },
      Kokkos::Max<double>(violation));
  return max_of(0.0, violation);
}

}  // namespace detail

/// Solves for the impulses of `contacts` (in: the warm start, out: the solution; at least
/// contacts.count entries) and writes the corrected velocities to `velocity_mps` (not the same
/// View as `free_velocity_mps`). See the top of this header.
template <class ExecSpace>
ProjectionReport project_contacts(const Contacts<typename ExecSpace::memory_space>& contacts,
                                  const typename Grains<typename ExecSpace::memory_space>::Scalar& inv_mass_per_kg,
                                  const typename Grains<typename ExecSpace::memory_space>::Vector& free_velocity_mps,
                                  const ImpulseView<typename ExecSpace::memory_space>& impulse_Ns,
                                  const typename Grains<typename ExecSpace::memory_space>::Vector& velocity_mps,
                                  const ProjectionSettings& settings,
                                  ProjectionWorkspace<typename ExecSpace::memory_space>& workspace) {
  const bool gauss_seidel = settings.scheme == ProjectionScheme::coloured_gauss_seidel;
  std::vector<int> colour_order;
  if (gauss_seidel) {
    colour_contacts<ExecSpace>(contacts, workspace.colouring, workspace.start_colour);
    colour_order = shuffled_colours(workspace.colouring.colour_count, settings.colour_order_seed);
    detail::colour_order<ExecSpace>(contacts, workspace.colouring, workspace.ordered, impulse_Ns, true);
  }
  apply_impulses<ExecSpace>(contacts, inv_mass_per_kg, free_velocity_mps, impulse_Ns, velocity_mps);

  ProjectionReport report;
  report.converged = contacts.count == 0;
  if (report.converged || settings.max_iterations < 1) {
    // nothing to solve
  } else if (!gauss_seidel) {
    while (detail::record_sweep(report,
                                detail::jacobi_sweep<ExecSpace>(contacts, inv_mass_per_kg, free_velocity_mps,
                                                                impulse_Ns, velocity_mps, settings),
                                settings)) {
    }
  } else if constexpr (Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename ExecSpace::memory_space>::accessible) {
    detail::gauss_seidel_sweeps_in_one_region<ExecSpace>(workspace, colour_order, inv_mass_per_kg, velocity_mps,
                                                         settings, report);
  } else {
    detail::gauss_seidel_sweeps_per_colour<ExecSpace>(workspace, colour_order, inv_mass_per_kg, velocity_mps, settings,
                                                      report);
  }
  if (gauss_seidel) {
    detail::colour_order<ExecSpace>(contacts, workspace.colouring, workspace.ordered, impulse_Ns, false);
    apply_impulses<ExecSpace>(contacts, inv_mass_per_kg, free_velocity_mps, impulse_Ns, velocity_mps);
    report.products += 0.5;
  }
  report.max_gap_violation_m = detail::max_gap_violation_m<ExecSpace>(contacts, velocity_mps, settings);
  report.products += 1.0;  // the first gather and the violation's pass
  return report;
}

}  // namespace grt
