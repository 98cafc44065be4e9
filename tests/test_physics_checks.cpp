// Physical checks of the coupled step (issue 7) on small scenes, each a property with a tolerance
// from the physics or the numerics:
//   - a static pile on the top wall with the gas on: no overpressure, no motion, gas conserved;
//   - the top wall carries the pile's weight, and the grains do not overlap;
//   - frictionless, perfectly inelastic contacts only dissipate: kinetic energy (gravity off) and
//     kinetic + potential energy (gravity on) never grow;
//   - a packed layer falling in a closed column reaches the Darcy plug speed.
// All run on Serial: one thread, no launch overhead on a busy machine.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "backends.hpp"
#include "small_scenes.hpp"
#include "solver/model/initial_packing.hpp"
#include "solver/model/simulation.hpp"
#include "solver/pressure/pressure_system.hpp"

namespace {

using Space = grt::test::SerialSpace;
constexpr double gravity_mps2 = 9.81;

/// Settings a user would pick for a static pile: the default contacts stop a solve at a residual
/// of 1e-5 d (30 APGD iterations at most), and a pile at rest creeps by that much per contact and
/// step (DefaultContactsJitterButStayNearRest); solves to 1e-9 d, 1000 iterations at most, hold
/// it to ~1e-6 d in 40 ms.
const std::vector<std::string> tight_contacts = {"contacts.tolerance_d=1e-9", "contacts.max_iterations=1000"};

/// A measured number in the test report (XML output), to three significant digits.
void record_value(const std::string& name, double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  ::testing::Test::RecordProperty(name, text);
}

/// Gravity reversed, towards the top wall, as the packing is settled.
grt::SimulationPhysics towards_top_wall(bool gas) {
  return {gas, 0.0, +gravity_mps2};
}

const grt::PlacedGrains& settled_grains() {
  static const grt::PackingResult packing = grt::make_packing<Space>(grt::test::small_scene());
  return packing.grains;
}

double max_displacement_m(const grt::SimulationSnapshot& a, const grt::SimulationSnapshot& b) {
  double largest = 0.0;
  for (std::size_t k = 0; k + 1 < a.position_m.size(); k += 2)
    largest =
        std::max(largest, std::hypot(b.position_m[k] - a.position_m[k], b.position_m[k + 1] - a.position_m[k + 1]));
  return largest;
}

/// make_packing stops at a mean kinetic energy of 0.02 m g d per grain (mm/s of creep): its
/// packing keeps compacting, and whether it then rests depends on the placement: with seeds 2-7
/// most of the 150 grains went on sliding, up to 0.56 d in 40 ms after a 0.2 s rest
/// (docs/validation.md §1). These checks are about a pile at rest, so the fixture makes one:
/// it rests the packing under reversed gravity with tight contacts and no slop (every overlap
/// recovered), stopping the grains every 20 steps for `quench_s`, until the next 20 ms without
/// quenches move no grain by more than 1e-3 d, for at most 1 s. A pile that does not come to rest
/// fails every check that uses it (PileComesToRest).
struct RestedPile {
  grt::SimulationSnapshot snapshot;
  double last_creep_d = 0.0;  ///< the largest displacement over the last 20 ms without quenches
};

const RestedPile& rested_pile() {
  static const RestedPile pile = [] {
    constexpr double quench_s = 0.04, still_s = 0.02, longest_rest_s = 1.0, at_rest_d = 1e-3;
    constexpr int steps_between_quenches = 20;
    std::vector<std::string> resting = tight_contacts;
    resting.push_back("contacts.overlap_slop_d=0");
    const grt::Scene scene = grt::test::small_scene(resting);
    grt::Simulation<Space> sim(scene, towards_top_wall(false), settled_grains());
    RestedPile rested;
    for (;;) {
      const double quench_end_s = sim.time_s() + quench_s;
      while (sim.time_s() < quench_end_s) {
        for (int s = 0; s < steps_between_quenches; ++s) sim.advance();
        sim.stop_grains();
      }
      const grt::SimulationSnapshot start = sim.snapshot();
      while (sim.time_s() < start.time_s + still_s) sim.advance();
      rested.snapshot = sim.snapshot();
      rested.last_creep_d = max_displacement_m(start, rested.snapshot) / scene.grains.diameter_m;
      if (rested.last_creep_d < at_rest_d || sim.time_s() > longest_rest_s) return rested;
    }
  }();
  return pile;
}

const grt::SimulationSnapshot& static_pile() {
  return rested_pile().snapshot;
}

double total_mass_kg(const grt::SimulationSnapshot& s, const grt::Scene& scene) {
  double m = 0.0;
  for (const double mi : grt::test::grain_masses_kg(s, scene.grains.density_kg_m3)) m += mi;
  return m;
}

struct RestRun {
  double max_displacement_d = 0.0, max_overpressure_Pa = 0.0, worst_gas_content_change = 0.0;
  double weight_pressure_Pa = 0.0;  ///< M g / (W d̄): the pile's weight on the top wall, per area
};

/// The static pile with the gas on: `settle_in_s` unrecorded, then `record_s` recorded.
RestRun rest_with_gas(const std::vector<std::string>& contacts, double settle_in_s, double record_s) {
  const grt::Scene scene = grt::test::small_scene(contacts);
  // The dry pile's snapshot continues with the gas at P₀, with its velocities and warm-start
  // impulses, so the contacts do not restart from cold.
  grt::Simulation<Space> sim(scene, towards_top_wall(true), static_pile());
  sim.advance();
  const double initial_content = sim.gas()->gas_content();
  while (sim.time_s() < static_pile().time_s + settle_in_s) sim.advance();
  const grt::SimulationSnapshot start = sim.snapshot();
  RestRun run;
  while (sim.time_s() < start.time_s + record_s) {
    sim.advance();
    run.max_overpressure_Pa = std::max(run.max_overpressure_Pa, grt::test::max_abs_overpressure_Pa(sim.snapshot()));
    run.worst_gas_content_change =
        std::max(run.worst_gas_content_change, std::abs(sim.gas()->gas_content() / initial_content - 1.0));
  }
  run.max_displacement_d = max_displacement_m(start, sim.snapshot()) / scene.grains.diameter_m;
  run.weight_pressure_Pa = total_mass_kg(start, scene) * gravity_mps2 / (scene.cell.width_m * scene.grains.diameter_m);
  return run;
}

void record(const RestRun& run) {
  record_value("max_overpressure_over_weight_pressure", run.max_overpressure_Pa / run.weight_pressure_Pa);
  record_value("max_displacement_d", run.max_displacement_d);
}

}  // namespace

TEST(StaticPile, PileComesToRest) {
  // The fixture's own precondition (rested_pile): measured 1.2e-8 to 3.3e-7 d over the last 20 ms
  // (7 placement seeds, both settlings).
  record_value("last_creep_d", rested_pile().last_creep_d);
  EXPECT_LT(rested_pile().last_creep_d, 1e-3);
}

TEST(StaticPile, RestsWithTheGasOnWithoutOverpressure) {
  // Grains at rest do not compress the gas: p' stays 0 up to what the residual creep makes.
  // Measured over 20 ms after 10 ms with the gas on, over 7 placement seeds and both the plain
  // and the over-relaxed settling: |p'| ≤ 8.1e-7 of the weight pressure, displacement ≤ 4.3e-6 d.
  // The bounds, 1e-3 and 1e-2 d, catch a pile that slides (0.4 d in 40 ms from the unrested
  // packing) or a gas force on grains at rest.
  const RestRun run = rest_with_gas(tight_contacts, 0.01, 0.02);
  record(run);
  EXPECT_LT(run.max_overpressure_Pa, 1e-3 * run.weight_pressure_Pa);
  EXPECT_LT(run.max_displacement_d, 1e-2);
  // Conservative fluxes: only the solver tolerance (1e-8) on a change that is itself ~0.
  EXPECT_LT(run.worst_gas_content_change, 1e-12);
}

TEST(StaticPile, DefaultContactsJitterButStayNearRest) {
  // The default contacts stop each solve at a residual of 1e-5 d (contacts.tolerance_d), so a
  // pile at rest creeps: up to 1e-5 d per contact and step, which through the pile's ~7 rows
  // and 400 steps of 1e-4 s is 0.03 d, with overlaps within the slop (1e-3 d per contact) held,
  // not recovered. Measured over 40 ms, over 7 placement seeds and both settlings: displacement
  // 0.0032-0.054 d, |p'| up to 6.8e-3 of the weight pressure (1000 iterations to 1e-9 d: 1e-6 d).
  // Far from motion, which gives p' of the order of the weight pressure and 0.4 d.
  const RestRun run = rest_with_gas({}, 0.0, 0.04);
  record(run);
  EXPECT_LT(run.max_overpressure_Pa, 2e-2 * run.weight_pressure_Pa);
  EXPECT_LT(run.max_displacement_d, 0.1);
  EXPECT_LT(run.worst_gas_content_change, 1e-12);
}

namespace {

double vertical_momentum_Ns(const grt::SimulationSnapshot& s, const grt::Scene& scene) {
  const std::vector<double> m = grt::test::grain_masses_kg(s, scene.grains.density_kg_m3);
  double p = 0.0;
  for (std::size_t i = 0; i < m.size(); ++i) p += m[i] * s.velocity_mps[2 * i + 1];
  return p;
}

struct WallLoad {
  double worst_balance_error = 0.0;  ///< max |ΔP_y − (M g Δt − λ_top + λ_bottom)| / (M g Δt) over steps
  double worst_step_error = 0.0;     ///< max |λ_top / (M g Δt) − 1| over steps
  double mean_error = 0.0;           ///< |Σ λ_top / (M g Σ Δt) − 1|
  double max_overlap_d = 0.0;
};

/// The static pile, gas off, for `steps` steps: the top wall's impulse against the weight.
WallLoad top_wall_load(const std::vector<std::string>& contacts, int steps) {
  const grt::Scene scene = grt::test::small_scene(contacts);
  grt::Simulation<Space> sim(scene, towards_top_wall(false), static_pile());
  const double weight_N = total_mass_kg(static_pile(), scene) * gravity_mps2;
  double momentum_Ns = vertical_momentum_Ns(static_pile(), scene), total_top_Ns = 0.0, total_weight_Ns = 0.0;
  WallLoad load;
  for (int s = 0; s < steps; ++s) {
    const grt::StepReport r = sim.advance();
    const double weight_Ns = weight_N * r.dt_s;
    const double top_Ns = sim.contacts().wall_impulse_Ns(grt::Wall::top);
    const double bottom_Ns = sim.contacts().wall_impulse_Ns(grt::Wall::bottom);
    const double next_momentum_Ns = vertical_momentum_Ns(sim.snapshot(), scene);
    load.worst_balance_error =
        std::max(load.worst_balance_error,
                 std::abs(next_momentum_Ns - momentum_Ns - (weight_Ns - top_Ns + bottom_Ns)) / weight_Ns);
    load.worst_step_error = std::max(load.worst_step_error, std::abs(top_Ns / weight_Ns - 1.0));
    load.max_overlap_d = std::max(load.max_overlap_d, r.max_overlap_m / scene.grains.diameter_m);
    momentum_Ns = next_momentum_Ns;
    total_top_Ns += top_Ns;
    total_weight_Ns += weight_Ns;
  }
  load.mean_error = std::abs(total_top_Ns / total_weight_Ns - 1.0);
  return load;
}

void record(const WallLoad& load) {
  record_value("worst_balance_error", load.worst_balance_error);
  record_value("worst_step_error", load.worst_step_error);
  record_value("mean_error", load.mean_error);
  record_value("max_overlap_d", load.max_overlap_d);
}

}  // namespace

TEST(StaticPile, TopWallCarriesTheWeight) {
  const WallLoad load = top_wall_load({}, 100);
  record(load);
  // Frictionless walls push along their normals only, and pair impulses cancel in pairs, so in
  // every step ΔP_y = M g Δt − λ_top + λ_bottom exactly, up to round-off on the pair impulses.
  EXPECT_LT(load.worst_balance_error, 1e-9);
  // Over 100 steps (10 ms) the pile's momentum stays ~0, so the top wall carries the weight on
  // average: measured within 1e-4; bound 1e-3.
  EXPECT_LT(load.mean_error, 1e-3);
  // Step by step the pile's momentum jitters: overlap recovery moves grains at r δ / Δt
  // (0.2 × 1e-8 m / 1e-4 s = 2e-5 m/s, 2 % of g Δt, on a pile with overlaps of 1e-8 m). The
  // rested pile has fewer: measured 0.025–0.12 % over 7 placement seeds and both settlings (the
  // unrested one gave 1.5–1.7 %). Bound 5 %.
  EXPECT_LT(load.worst_step_error, 5e-2);
  // Overlaps: the violations an unconverged solve leaves (≤ 5e-9 m per step) are removed at 20 %
  // per step, so they stay near 2.5e-8 m ≈ 2e-4 d (measured 1e-4 d); bound 1e-3 d, far below
  // the 0.2 d at which a run stops.
  EXPECT_LT(load.max_overlap_d, 1e-3);
}

namespace {

constexpr grt::SimulationPhysics no_gas_no_gravity{false, 0.0, 0.0};

/// The largest overlap between two grains (m; 0 if none); O(N²), for small packings.
double largest_overlap_m(const grt::PlacedGrains& g) {
  double largest = 0.0;
  for (std::size_t i = 0; i < g.x_m.size(); ++i)
    for (std::size_t j = i + 1; j < g.x_m.size(); ++j)
      largest = std::max(
          largest, 0.5 * (g.diameter_m[i] + g.diameter_m[j]) - std::hypot(g.x_m[i] - g.x_m[j], g.y_m[i] - g.y_m[j]));
  return largest;
}

/// The settled packing at t = 0 with velocities drawn from N(0, σ²) per component (seeded).
grt::SimulationSnapshot packing_with_random_velocities(const grt::Scene& scene, double sigma_mps) {
  grt::SimulationSnapshot s = grt::Simulation<Space>(scene, no_gas_no_gravity, settled_grains()).snapshot();
  std::mt19937_64 rng(3);
  std::normal_distribution<double> velocity(0.0, sigma_mps);
  for (grt::Real& v : s.velocity_mps) v = grt::Real(velocity(rng));
  return s;
}

struct EnergyHistory {
  double initial_J = 0.0, final_J = 0.0;
  double largest_rise_J = 0.0;  ///< max over steps of E(n+1) − E(n), 0 if E never rises
};

/// Runs `steps` steps of `sim`, tracking `energy` (J) after each.
template <class Energy>
EnergyHistory energy_history(grt::Simulation<Space>& sim, int steps, Energy&& energy) {
  EnergyHistory h;
  double e = h.initial_J = energy();
  for (int s = 0; s < steps; ++s) {
    sim.advance();
    const double next = energy();
    h.largest_rise_J = std::max(h.largest_rise_J, next - e);
    e = next;
  }
  h.final_J = e;
  return h;
}

EnergyHistory kinetic_energy_without_gravity(double sigma_mps, const std::vector<std::string>& contacts = {}) {
  const grt::Scene scene = grt::test::small_scene(contacts);
  grt::Simulation<Space> sim(scene, no_gas_no_gravity, packing_with_random_velocities(scene, sigma_mps));
  return energy_history(sim, 300, [&] { return sim.kinetic_energy_J(); });
}

/// Kinetic + potential energy of the grains under gravity −g ŷ (J).
double mechanical_energy_J(const grt::SimulationSnapshot& s, const std::vector<double>& mass_kg) {
  double e = 0.0;
  for (std::size_t i = 0; i < mass_kg.size(); ++i) {
    const double vx = s.velocity_mps[2 * i], vy = s.velocity_mps[2 * i + 1];
    e += mass_kg[i] * (0.5 * (vx * vx + vy * vy) + gravity_mps2 * s.position_m[2 * i + 1]);
  }
  return e;
}

struct Fall {
  EnergyHistory energy;
  double weight_times_d_J = 0.0;  ///< M g d̄: the potential energy of lifting the pile by a diameter
};

/// The packing released from the top wall, gas off: it falls ~2.5 mm, lands on the bottom wall
/// after ~27 ms (300 steps) and comes to rest; 600 steps are ~50 ms.
Fall fall_to_the_bottom(const std::vector<std::string>& contacts) {
  const grt::Scene scene = grt::test::small_scene(contacts);
  grt::Simulation<Space> sim(scene, {false, 0.0, -gravity_mps2}, settled_grains());
  const std::vector<double> mass_kg = grt::test::grain_masses_kg(sim.snapshot(), scene.grains.density_kg_m3);
  Fall fall;
  fall.weight_times_d_J = total_mass_kg(sim.snapshot(), scene) * gravity_mps2 * scene.grains.diameter_m;
  fall.energy = energy_history(sim, 600, [&] { return mechanical_energy_J(sim.snapshot(), mass_kg); });
  return fall;
}

}  // namespace

TEST(Energy, KineticEnergyNeverGrowsWithoutASource) {
  // Gas off, gravity off, a dense packing with random velocities (σ = 1 cm/s): frictionless,
  // perfectly inelastic contacts only take energy out; nothing puts it in. Measured: KE drops
  // to 28 % in the first step (most relative velocities point into contacts) and never rises.
  // That is a property of the solved contact problem, so the contacts are solved tightly: a
  // solve stopped at contacts.tolerance_d leaves velocity errors of up to tolerance_d·d̄/Δt,
  // whose energy (~1e-16 J at the default 1e-5) can show as a rise.
  const EnergyHistory h = kinetic_energy_without_gravity(0.01, tight_contacts);
  record_value("final_over_initial", h.final_J / h.initial_J);
  record_value("largest_rise_J", h.largest_rise_J);
  EXPECT_LT(h.final_J, 0.5 * h.initial_J);
  // A step without any contact leaves the velocities bit for bit; allow round-off only.
  EXPECT_LE(h.largest_rise_J, 1e-12 * h.initial_J);
}

TEST(Energy, RecoveringOverlapsAddsOnlyTheOverlapsEnergy) {
  // The source that remains: overlap recovery pushes overlapping grains apart at r δ / Δt. The
  // settled packing has overlaps up to δ ≈ 1.2e-8 m, so a grain gains at most ~½ m (r δ/Δt)²
  // (1.2e-4 m/s at Δt = 2e-5 s): with σ = 1e-5 m/s KE rises 19-fold in the first step, to
  // 6e-16 J, 3e-4 m̄ g d̄ per pile. Bound: every grain at the recovery speed of the largest overlap.
  const grt::Scene scene = grt::test::small_scene();
  const EnergyHistory h = kinetic_energy_without_gravity(1e-5);
  record_value("largest_rise_J", h.largest_rise_J);
  const double recovery_mps = scene.contacts.overlap_recovery * largest_overlap_m(settled_grains()) / scene.time.dt_s;
  const double bound_J =
      0.5 * total_mass_kg(packing_with_random_velocities(scene, 0.0), scene) * recovery_mps * recovery_mps;
  EXPECT_GT(h.largest_rise_J, 0.0);  // it is there: this test documents its size
  EXPECT_LT(h.largest_rise_J, bound_J);
}

TEST(Energy, KineticPlusPotentialNeverGrowsInAFall) {
  // Gravity on, gas off: the packing falls, lands and stops. Semi-implicit Euler loses
  // ½ m g² Δt² per step in free fall, inelastic contacts dissipate the landing: E = KE + m g y
  // never rises. With contacts solved to 1e-6 none of the 600 steps rises (measured); allow the
  // round-off of E ≈ 25 M g d̄ (1e-12 of M g d̄).
  const Fall fall = fall_to_the_bottom(tight_contacts);
  record_value("largest_rise_Mgd", fall.energy.largest_rise_J / fall.weight_times_d_J);
  record_value("energy_lost_Mgd", (fall.energy.initial_J - fall.energy.final_J) / fall.weight_times_d_J);
  EXPECT_GT(fall.energy.initial_J - fall.energy.final_J, 10.0 * fall.weight_times_d_J);  // it fell ~20 d
  EXPECT_LE(fall.energy.largest_rise_J, 1e-12 * fall.weight_times_d_J);
}

TEST(Energy, DefaultContactsAddAtMostTheOverlapsPotentialEnergy) {
  // With the default 50 sweeps the landing leaves overlaps up to ~1.7e-4 d, and recovering them
  // lifts grains: measured, E rose in 3 of 600 steps, by at most 4.8e-5 M g d̄. Bound: the whole
  // pile lifted by 1e-3 d (the overlap bound of these checks), 1e-3 M g d̄.
  const Fall fall = fall_to_the_bottom({});
  record_value("largest_rise_Mgd", fall.energy.largest_rise_J / fall.weight_times_d_J);
  EXPECT_LT(fall.energy.largest_rise_J, 1e-3 * fall.weight_times_d_J);
}

namespace {

/// A closed column 15 grains (6 grid intervals) wide and 6 mm high with 300 grains, ~20 rows:
/// too narrow for fingers, so the packed layer falls as a plug while air flows up through it.
grt::Scene darcy_column() {
  return grt::default_scene(
      {"cell.width_m=0.0021", "cell.height_m=0.006", "grains.count=300", "packing.max_time_s=0.05", "time.end_s=0.05"});
}

grt::GasParameters gas_parameters(const grt::Scene& scene) {
  grt::GasParameters gas;
  gas.viscosity_Pa_s = scene.gas.viscosity_Pa_s;
  gas.grain_diameter_m = scene.grains.diameter_m;
  gas.carman_kozeny_constant = scene.gas.kozeny_constant;
  gas.permeability_cutoff_solid_fraction = scene.gas.solid_fraction_cutoff;
  return gas;
}

/// Solid fraction of a node row above which the row is inside the plug; the rows at its edges
/// are blurred by the smoothing (the node spacing is 2.5 d).
constexpr double plug_core_solid_fraction = 0.45;

/// The Darcy speed of the plug's core rows: each row holds its weight ρ_s g ρ_j Δy with the
/// pressure drop μ u Δy / κ_j, the rows in series, so u = ρ_s g Σ ρ_j / (μ Σ 1/κ_j); within a row
/// the columns are in parallel, κ_j = the row's mean permeability, each node weighted by the
/// width of its control volume (half on the side walls). 0 if no row is packed.
double darcy_plug_speed_mps(const grt::SimulationSnapshot& s, const grt::Scene& scene) {
  const grt::NodeGrid grid = grt::scene_node_grid(scene);
  const grt::GasParameters gas = gas_parameters(scene);
  double sum_rho = 0.0, sum_inverse_kappa = 0.0;
  for (int j = 0; j < grid.ny; ++j) {
    double rho = 0.0, kappa = 0.0;
    for (int i = 0; i < grid.nx; ++i) {
      const double node_rho = s.solid_fraction[std::size_t(j) * grid.nx + i];
      const double width_share = (i == 0 || i == grid.nx - 1 ? 0.5 : 1.0) / (grid.nx - 1);
      rho += width_share * node_rho;
      kappa += width_share * grt::carman_kozeny_permeability_m2(node_rho, gas);
    }
    if (rho > plug_core_solid_fraction) sum_rho += rho, sum_inverse_kappa += 1.0 / kappa;
  }
  if (sum_inverse_kappa == 0.0) return 0.0;
  return scene.grains.density_kg_m3 * gravity_mps2 * sum_rho / (scene.gas.viscosity_Pa_s * sum_inverse_kappa);
}

/// Mean downward velocity of the upper half of the grains (m/s). The plug's top is stable (air
/// above grains), while its bottom sheds grains that rain ahead of it (the instability): the
/// upper half is the plug.
double plug_fall_speed_mps(const grt::SimulationSnapshot& s) {
  std::vector<std::pair<double, double>> height_and_vy;
  for (std::size_t i = 0; i < s.diameter_m.size(); ++i)
    height_and_vy.emplace_back(s.position_m[2 * i + 1], s.velocity_mps[2 * i + 1]);
  std::sort(height_and_vy.begin(), height_and_vy.end());
  const std::size_t half = height_and_vy.size() / 2;
  double sum = 0.0;
  for (std::size_t i = half; i < height_and_vy.size(); ++i) sum += height_and_vy[i].second;
  return -sum / double(height_and_vy.size() - half);
}

/// Time averages over [from_s, to_s] of the plug's measured and Darcy speeds.
std::pair<double, double> plug_speeds_mps(double from_s, double to_s) {
  const grt::Scene scene = darcy_column();
  grt::Simulation<Space> sim(scene, grt::SimulationPhysics::of(scene), grt::make_packing<Space>(scene).grains);
  double measured = 0.0, darcy = 0.0;
  while (sim.time_s() < to_s) {
    sim.advance();
    if (sim.time_s() < from_s) continue;
    const grt::SimulationSnapshot s = sim.snapshot();
    measured += plug_fall_speed_mps(s);
    darcy += darcy_plug_speed_mps(s, scene);
  }
  return {measured, darcy};  // equal steps after the start (Δt = dt_max): the sums' ratio is the averages'
}

}  // namespace

TEST(Darcy, PackedLayerFallsAtThePlugSpeed) {
  // The gas builds the pressure that holds the plug within a few relaxation times u0/g ≈ 1.2 ms;
  // from 5 ms on, the plug falls at a steady speed, compared with u0 = κ ρ_s ρ g / μ of its
  // measured core (ρ ≈ 0.53, u0 ≈ 12 mm/s). Measured ratio 0.91 (0.87–0.99 step to step): the
  // rows at the plug's edges (excluded from u0) take part of the pressure drop. Tolerance 15 %:
  // κ ∝ φ³/ρ² changes by 10 % per 0.01 of ρ, and the core rows' ρ varies by that between rows
  // and steps. It fails for a gas force or permeability off by more than ~25 % (a missing 1/ρ
  // in the gas force is a factor 2).
  const auto [measured_mps, darcy_mps] = plug_speeds_mps(0.005, 0.025);
  record_value("measured_over_darcy", measured_mps / darcy_mps);
  EXPECT_NEAR(measured_mps / darcy_mps, 1.0, 0.15);
}
