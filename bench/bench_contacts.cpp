// Contact detection, colouring, warm start and the projection sweeps.
//
// Detection, colouring and warm start run on a random dense packing (area fraction ~0.8, alert
// distance 0.1 d) at 1e4 and 1e5 grains (and 1e6 with GRT_BENCH_LONG=1: cold_arguments and
// warm_arguments say which sweeps are long). The sweeps solve one time step (Δt = 2e-5 s) of
// a packing at rest against the top wall under gravity towards it, for every scheme to a natural
// residual (times Δt) of 1e-3 ... 1e-6 mean diameters (at most 20000 sweeps): from zero impulses
// (BM_ContactSweeps), the step after, warm-started (BM_ContactSweepsWarmStarted), and the same
// packing falling, its grains jostled by random velocities of ±0.05 m/s so that contacts open
// and close everywhere (BM_ContactSweepsFalling). The first step closes the gaps (up to ~3e-9 m)
// of the lattice; the second starts with every contact closed, a hyperstatic packing whose
// impulses are not unique. Besides the time, each solve reports its error against a tightly
// converged one (Gauss–Seidel to 1e-10 d̄), the largest grain velocity difference times Δt in
// mean diameters (`error_d`; not at 1e6 grains): time against accuracy, to pick a solver by.
// Bytes are what each kernel must read and write, counted once per entry.

#include <Kokkos_Core.hpp>

#include <Kokkos_Random.hpp>

#include <cmath>

#include "bandwidth.hpp"
#include "bench_options.hpp"
#include "dense_packing.hpp"
#include "kernels/cell_binning.hpp"
#include "kernels/contact_colouring.hpp"
#include "kernels/contact_detection.hpp"
#include "kernels/contact_projection.hpp"
#include "kernels/contact_solver.hpp"

namespace {

using grt::bench::Space;
using Mem = Space::memory_space;
using grt::Real;

constexpr double alert_fraction = 0.1;  ///< alert distance over the mean diameter
constexpr double dt_s = 2e-5;
constexpr double gravity_mps2 = 9.81;
constexpr int sweep_cap = 20000;

struct Detected {
  grt::bench::Packing packing;
  grt::CellBins<Mem> bins;
  grt::Contacts<Mem> contacts;
  grt::DetectionSettings settings;
};

Detected detected(grt::bench::Packing packing) {
  Detected d;
  d.packing = packing;
  d.settings = {packing.width_m, packing.height_m, alert_fraction * grt::bench::bench_diameter_m};
  const auto grid = grt::CellGrid::for_box(packing.width_m, packing.height_m,
                                           packing.largest_diameter_m + d.settings.alert_distance_m);
  grt::bin_grains<Space>(packing.grains.position_m, grid, d.bins);
  grt::detect_contacts<Space>(packing.grains, d.bins, d.settings, d.contacts);
  return d;
}

void contact_counters(benchmark::State& state, const grt::Contacts<Mem>& contacts, double grains) {
  state.counters["contacts"] = contacts.count;
  state.counters["contacts_per_grain"] = contacts.count / grains;
}

void BM_DetectContacts(benchmark::State& state) {
  auto d = detected(grt::bench::random_dense_packing(state.range(0)));
  const double n = double(d.packing.grains.size()), cells = d.bins.grid.cell_count();
  const double contacts = d.contacts.count, incidences = d.contacts.incident_count;
  // Read per grain: position, diameter, inverse mass, cell, place in the sorted list; per cell:
  // offset. Write per grain: two offsets; per contact: members, key, normal, gap, w; per
  // incidence: one code.
  const double bytes = n * (4 * sizeof(Real) + 4 * sizeof(int)) + cells * sizeof(int) +
                       contacts * (2 * sizeof(int) + sizeof(std::int64_t) + 4 * sizeof(Real)) +
                       incidences * sizeof(int);
  grt::bench::run_kernel(state, bytes,
                         [&] { grt::detect_contacts<Space>(d.packing.grains, d.bins, d.settings, d.contacts); });
  contact_counters(state, d.contacts, n);
}

void BM_ColourContacts(benchmark::State& state) {
  const auto d = detected(grt::bench::random_dense_packing(state.range(0)));
  grt::ContactColouring<Mem> colouring;
  grt::colour_contacts<Space>(d.contacts, colouring);
  // Read per contact: members and key; per grain: incidence offsets; per incidence: a code.
  // Write per contact: its colour and its place in the list by colour.
  const double bytes = double(d.contacts.count) * (4 * sizeof(int) + sizeof(std::int64_t)) +
                       double(d.packing.grains.size()) * sizeof(int) + double(d.contacts.incident_count) * sizeof(int);
  grt::bench::run_kernel(state, bytes, [&] { grt::colour_contacts<Space>(d.contacts, colouring); });
  contact_counters(state, d.contacts, double(d.packing.grains.size()));
  state.counters["colours"] = colouring.colour_count;
  state.counters["rounds"] = colouring.rounds;
}

void BM_WarmStartImpulses(benchmark::State& state) {
  // The previous step's contacts are this step's, so every key is found.
  const auto d = detected(grt::bench::random_dense_packing(state.range(0)));
  grt::ImpulseView<Mem> previous("previous_impulse", d.contacts.count), impulse;
  Kokkos::deep_copy(previous, 1.0);
  grt::warm_start_impulses<Space>(d.contacts, previous, d.contacts, impulse);
  // Read: new keys and first grains, old offsets, the old key and impulse found; write: new
  // impulses.
  const double bytes = double(d.contacts.count) * (2 * sizeof(std::int64_t) + sizeof(int) + 2 * sizeof(double)) +
                       double(d.packing.grains.size() + 1) * sizeof(int);
  grt::bench::run_kernel(state, bytes,
                         [&] { grt::warm_start_impulses<Space>(d.contacts, previous, d.contacts, impulse); });
  contact_counters(state, d.contacts, double(d.packing.grains.size()));
}

/// Bytes one sweep must move. Gauss–Seidel, per contact (in colour order): members, normal, gap,
/// w, impulse read and written, and per member grain its velocity read and written and its
/// inverse mass. Jacobi, per contact: the same with velocities only read; then per grain:
/// offsets, free velocity, inverse mass, velocity written, and per incidence: code, impulse,
/// normal. APGD, per contact: the record, three impulses and two velocities per member; then the
/// gather as Jacobi's, with two velocities more read per grain.
double sweep_bytes(grt::ProjectionScheme scheme, const grt::Contacts<Mem>& contacts, double grains, double members) {
  const double record = 2 * sizeof(int) + 4 * sizeof(Real) + 2 * sizeof(double);
  if (scheme == grt::ProjectionScheme::coloured_gauss_seidel)
    return contacts.count * record + members * 5 * sizeof(Real);
  if (scheme == grt::ProjectionScheme::apgd)
    return contacts.count * (record + 2 * sizeof(double)) + members * 4 * sizeof(Real) +
           grains * (sizeof(int) + 9 * sizeof(Real)) +
           contacts.incident_count * (sizeof(int) + sizeof(double) + 2 * sizeof(Real));
  return contacts.count * record + members * 2 * sizeof(Real) + grains * (sizeof(int) + 5 * sizeof(Real)) +
         contacts.incident_count * (sizeof(int) + sizeof(double) + 2 * sizeof(Real));
}

/// Variants of the sweeps: 0 = Jacobi at the default ω = 0.5, 1 = Jacobi at ω = 0.7 (the
/// fastest that converges on the first step: 0.8 diverges), 2 = coloured Gauss–Seidel, 3 = the
/// same over-relaxed (projected SOR) at ω = 1.6, 4 = at ω = 1.3, 5 = APGD (its sweeps are its
/// iterations, each a pass over the contacts and a gather). Variant 6 is the reference:
/// Gauss–Seidel to 1e-10 d̄.
constexpr int reference_variant = 6;
grt::ProjectionSettings sweep_settings(int variant, int tolerance_exponent) {
  grt::ProjectionSettings s;
  s.scheme = variant == 5   ? grt::ProjectionScheme::apgd
             : variant >= 2 ? grt::ProjectionScheme::coloured_gauss_seidel
                            : grt::ProjectionScheme::jacobi;
  if (variant == 1) s.jacobi_relaxation = 0.7;
  if (variant == 3) s.gauss_seidel_relaxation = 1.6;
  if (variant == 4) s.gauss_seidel_relaxation = 1.3;
  s.dt_s = dt_s;
  s.residual_tolerance_m = std::pow(10.0, -double(tolerance_exponent)) * grt::bench::bench_diameter_m;
  s.max_iterations = sweep_cap;
  return s;
}

const char* variant_name(int variant) {
  const char* names[] = {"jacobi_w0.5",       "jacobi_w0.7",       "gauss_seidel",
                         "gauss_seidel_w1.6", "gauss_seidel_w1.3", "apgd"};
  return names[variant];
}

/// One step of the resting packing under gravity towards the top wall.
struct SweepProblem {
  Detected detected;
  grt::Grains<Mem>::Vector free_velocity, velocity;
  grt::ImpulseView<Mem> start, impulse;  ///< the impulses each solve starts from, and its result
};

SweepProblem resting_step(long grains) {
  SweepProblem p;
  p.detected = detected(grt::bench::resting_packing(grains));
  const int n = int(p.detected.packing.grains.size());
  p.free_velocity = grt::Grains<Mem>::Vector("free_velocity", n);
  p.velocity = grt::Grains<Mem>::Vector("velocity", n);
  Kokkos::deep_copy(Kokkos::subview(p.free_velocity, Kokkos::ALL, 1), Real(gravity_mps2 * dt_s));
  p.start = grt::ImpulseView<Mem>("start_impulse", p.detected.contacts.count);
  p.impulse = grt::ImpulseView<Mem>("impulse", p.detected.contacts.count);
  return p;
}

grt::ProjectionReport solve(SweepProblem& p, const grt::ProjectionSettings& settings,
                            grt::ContactSolverWorkspace<Mem>& workspace) {
  Kokkos::deep_copy(p.impulse, p.start);
  return grt::solve_contacts<Space>(p.detected.contacts, p.detected.packing.grains.inv_mass_per_kg, p.free_velocity,
                                    p.impulse, p.velocity, settings, workspace);
}

/// x += Δt·v, and the next step's free velocity v + gΔt towards the top.
void advance(const grt::Grains<Mem>::Vector& position, const grt::Grains<Mem>::Vector& velocity,
             const grt::Grains<Mem>::Vector& free_velocity) {
  Kokkos::parallel_for(
      "bench::advance", Kokkos::RangePolicy<Space>(0, position.extent(0)), KOKKOS_LAMBDA(const int i) {
        position(i, 0) += Real(dt_s) * velocity(i, 0);
        position(i, 1) += Real(dt_s) * velocity(i, 1);
        free_velocity(i, 0) = velocity(i, 0);
        free_velocity(i, 1) = velocity(i, 1) + Real(gravity_mps2 * dt_s);
      });
}

/// The second step: the first solved (Gauss–Seidel to 1e-8), the grains moved, contacts
/// detected again, and the impulses warm-started from the first step's.
SweepProblem warm_started_second_step(long grains) {
  SweepProblem first = resting_step(grains);
  grt::ContactSolverWorkspace<Mem> workspace;
  solve(first, sweep_settings(2, 8), workspace);
  SweepProblem second = first;
  second.detected.contacts = grt::Contacts<Mem>();
  second.free_velocity = grt::Grains<Mem>::Vector("free_velocity", first.velocity.extent(0));
  advance(first.detected.packing.grains.position_m, first.velocity, second.free_velocity);
  auto& d = second.detected;
  grt::bin_grains<Space>(d.packing.grains.position_m, d.bins.grid, d.bins);
  grt::detect_contacts<Space>(d.packing.grains, d.bins, d.settings, d.contacts);
  second.start = grt::ImpulseView<Mem>("start_impulse", d.contacts.count);
  grt::warm_start_impulses<Space>(first.detected.contacts, first.impulse, d.contacts, second.start);
  second.impulse = grt::ImpulseView<Mem>("impulse", d.contacts.count);
  second.velocity = grt::Grains<Mem>::Vector("velocity", first.velocity.extent(0));
  return second;
}

/// One step of the resting packing with every grain given a random velocity of up to
/// ±jostle_mps in each direction (fixed seed) on top of gravity's.
SweepProblem falling_step(long grains) {
  constexpr double jostle_mps = 0.05;
  SweepProblem p = resting_step(grains);
  Kokkos::Random_XorShift64_Pool<Space> pool(7);
  auto v = p.free_velocity;
  Kokkos::parallel_for(
      "bench::jostle", Kokkos::RangePolicy<Space>(0, v.extent(0)), KOKKOS_LAMBDA(const int i) {
        auto generator = pool.get_state();
        v(i, 0) += Real(generator.drand(-jostle_mps, jostle_mps));
        v(i, 1) += Real(generator.drand(-jostle_mps, jostle_mps));
        pool.free_state(generator);
      });
  return p;
}

/// The largest |v − v_reference| over the grains, times Δt, in mean diameters.
double velocity_error_d(const grt::Grains<Mem>::Vector& velocity, const grt::Grains<Mem>::Vector& reference) {
  double largest = 0.0;
  Kokkos::parallel_reduce(
      "bench::velocity_error", Kokkos::RangePolicy<Space>(0, velocity.extent(0)),
      KOKKOS_LAMBDA(const int i, double& m) {
        for (int d = 0; d < 2; ++d) m = grt::max_of(m, grt::abs_of(double(velocity(i, d)) - double(reference(i, d))));
      },
      Kokkos::Max<double>(largest));
  return largest * dt_s / grt::bench::bench_diameter_m;
}

/// Times solves of `p` from its start impulses; bytes are the sweeps' (colouring, gathers and
/// the final measures are in the time, not in the bytes).
void run_sweeps(benchmark::State& state, SweepProblem& p) {
  const int variant = int(state.range(0));
  const auto settings = sweep_settings(variant, int(state.range(1)));
  grt::ContactSolverWorkspace<Mem> workspace;
  const auto report = solve(p, settings, workspace);  // untimed: the sweep count, and a warm-up
  const auto& contacts = p.detected.contacts;
  const double grains = double(p.detected.packing.grains.size());
  const double bytes = report.iterations * sweep_bytes(settings.scheme, contacts, grains, contacts.incident_count);
  grt::Grains<Mem>::Vector solution("solution", p.velocity.extent(0));
  Kokkos::deep_copy(solution, p.velocity);
  if (grains < 1e6) {
    grt::ContactSolverWorkspace<Mem> reference_workspace;
    solve(p, sweep_settings(reference_variant, 10), reference_workspace);
    state.counters["error_d"] = velocity_error_d(solution, p.velocity);
  }
  grt::bench::run_kernel(state, bytes, [&] { solve(p, settings, workspace); });
  state.SetLabel(variant_name(variant));
  contact_counters(state, contacts, grains);
  state.counters["sweeps"] = report.iterations;
  state.counters["converged"] = report.converged;
  state.counters["residual_d"] = report.residual_m / grt::bench::bench_diameter_m;
  state.counters["relative_change"] = report.relative_impulse_change;
  state.counters["gap_violation_m"] = report.max_gap_violation_m;
  if (settings.scheme == grt::ProjectionScheme::coloured_gauss_seidel)
    state.counters["colours"] = workspace.sweeps.colouring.colour_count;
}

void BM_ContactSweeps(benchmark::State& state) {
  auto p = resting_step(state.range(2));
  run_sweeps(state, p);
}

void BM_ContactSweepsWarmStarted(benchmark::State& state) {
  auto p = warm_started_second_step(state.range(2));
  run_sweeps(state, p);
}

void BM_ContactSweepsFalling(benchmark::State& state) {
  auto p = falling_step(state.range(2));
  run_sweeps(state, p);
}

/// {variant, tolerance exponent, grains}: every tolerance at 1e4 grains, 1e-3 and 1e-4 at 1e5
/// for Gauss–Seidel and APGD; with GRT_BENCH_LONG=1 every tolerance at 1e5 as well, and 1e-3 and
/// 1e-4 at 1e6 (tighter solves take minutes there on two cores).
void cold_arguments(benchmark::internal::Benchmark* b) {
  const bool all = grt::bench::long_benchmarks();
  for (long grains : {10000L, 100000L, 1000000L})
    for (int exponent : {3, 4, 5, 6})
      for (int variant : {0, 1, 2, 3, 4, 5}) {
        const bool quick = grains == 10000L || (grains == 100000L && exponent <= 4 && (variant == 2 || variant == 5));
        const bool slow_ok = grains < 1000000L || exponent <= 4;
        if (all ? slow_ok : quick) b->Args({variant, exponent, grains});
      }
}

/// The second step is a fully closed packing, where the sweeps need thousands of iterations:
/// 1e4 grains only, to 1e-4 d̄ (every tolerance with GRT_BENCH_LONG=1).
void warm_arguments(benchmark::internal::Benchmark* b) {
  for (int exponent : {3, 4, 5, 6})
    for (int variant : {0, 1, 2, 3, 4, 5})
      if (exponent <= 4 || grt::bench::long_benchmarks()) b->Args({variant, exponent, 10000L});
}

/// 1e4 and 1e5 grains; 1e6 as well with GRT_BENCH_LONG=1.
void grain_counts(benchmark::internal::Benchmark* b) {
  for (long grains : {10000L, 100000L, 1000000L})
    if (grains < 1000000L || grt::bench::long_benchmarks()) b->Arg(grains);
}

}  // namespace

BENCHMARK(BM_DetectContacts)->Apply(grain_counts)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ColourContacts)->Apply(grain_counts)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WarmStartImpulses)->Apply(grain_counts)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ContactSweeps)->Apply(cold_arguments)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ContactSweepsFalling)
    ->Apply(cold_arguments)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ContactSweepsWarmStarted)
    ->Apply(warm_arguments)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
