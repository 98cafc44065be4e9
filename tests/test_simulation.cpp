// The coupled time step on small scenes: a settled packing, gas conservation over a coupled
// run in a closed cell, grains inside the cell with bounded overlap, gas off => no gas work,
// bit-identical restarts from a snapshot, a real checkpoint passing the value checks of a file
// read back, a dry snapshot continued with the gas on, the time step held at its floor, and
// bitwise agreement of Serial and the default space.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "backends.hpp"
#include "small_scenes.hpp"
#include "solver/io/snapshot_checks.hpp"
#include "solver/model/initial_packing.hpp"
#include "solver/model/simulation.hpp"
#include "solver/model/simulation_checkpoint.hpp"

namespace {

// The physics tests run on Serial (one thread, no launch overhead on a busy machine); the
// determinism test compares it with the default space.
using Space = grt::test::SerialSpace;
using grt::test::small_scene;

const grt::PlacedGrains& settled_grains() {
  static const grt::PackingResult packing = grt::make_packing<Space>(small_scene());
  return packing.grains;
}

template <class ExecSpace>
std::vector<grt::Real> run_positions(const grt::Scene& scene, int steps) {
  grt::Simulation<ExecSpace> sim(scene, grt::SimulationPhysics::of(scene), settled_grains());
  for (int s = 0; s < steps; ++s) sim.advance();
  return sim.snapshot().position_m;
}

}  // namespace

TEST(Packing, SettlesAgainstTheTopWall) {
  const auto& g = settled_grains();
  const grt::Scene scene = small_scene();
  ASSERT_EQ(long(g.x_m.size()), 150);
  double lowest_top = 1.0;
  for (std::size_t i = 0; i < g.x_m.size(); ++i) {
    EXPECT_GT(g.y_m[i], 0.0);
    EXPECT_LT(g.y_m[i], scene.cell.height_m);
    lowest_top = std::min(lowest_top, g.y_m[i]);
  }
  // 150 grains, ~21 per row, dense: ~7 rows of ~0.12 mm below the top wall.
  EXPECT_GT(lowest_top, scene.cell.height_m - 1.6e-3);
  for (std::size_t i = 0; i < g.x_m.size(); ++i)
    for (std::size_t j = i + 1; j < g.x_m.size(); ++j) {
      const double overlap =
          0.5 * (g.diameter_m[i] + g.diameter_m[j]) - std::hypot(g.x_m[i] - g.x_m[j], g.y_m[i] - g.y_m[j]);
      EXPECT_LT(overlap, 0.01 * scene.grains.diameter_m) << i << " " << j;
    }
}

TEST(Simulation, GasContentIsConservedInTheClosedCell) {
  const grt::Scene scene = small_scene({"pressure.tolerance=1e-12"});
  grt::Simulation<Space> sim(scene, grt::SimulationPhysics::of(scene), settled_grains());
  sim.advance();  // the first step only smooths: P = P0 before any move
  const double initial = sim.gas()->gas_content();
  double worst = 0.0;
  for (int s = 0; s < 200; ++s) {
    const grt::StepReport r = sim.advance();
    ASSERT_TRUE(r.pressure.converged()) << r.pressure.message;
    worst = std::max(worst, std::abs(sim.gas()->gas_content() / initial - 1.0));
  }
  // Conservative fluxes: only the solver tolerance (1e-12 relative residual) and round-off remain.
  EXPECT_LT(worst, 1e-9);
  // The grains really moved and the gas really responded.
  EXPECT_GT(sim.time_s(), 1e-3);
}

TEST(Simulation, GrainsStayInsideWithBoundedOverlap) {
  const grt::Scene scene = small_scene();
  grt::Simulation<Space> sim(scene, grt::SimulationPhysics::of(scene), settled_grains());
  for (int s = 0; s < 300; ++s) {
    const grt::StepReport r = sim.advance();  // throws SimulationError on any violation
    EXPECT_EQ(r.health.outside, 0);
    EXPECT_LT(r.max_overlap_m, scene.contacts.max_overlap_d * scene.grains.diameter_m);
  }
}

TEST(Simulation, GasOffDoesNoGasWork) {
  const grt::Scene scene = small_scene({"gas.enabled=false"});
  grt::Simulation<Space> sim(scene, grt::SimulationPhysics::of(scene), settled_grains());
  for (int s = 0; s < 50; ++s) EXPECT_FALSE(sim.advance().gas_ran);
  EXPECT_EQ(sim.gas(), nullptr);
  for (const char* phase : {"smoothing", "pressure", "gas force"}) {
    EXPECT_EQ(sim.timer().seconds(phase), 0.0) << phase;
  }
  EXPECT_TRUE(sim.snapshot().overpressure_Pa.empty());
}

TEST(Simulation, GasOnFallsSlowerThanGasOff) {
  // The closed cell's air must hold the packing back (Darcy drag): after 10 ms free of the top
  // wall, the grains' mean velocity with gas is far below the free fall g t.
  const auto mean_vy = [](const grt::Scene& scene) {
    grt::Simulation<Space> sim(scene, grt::SimulationPhysics::of(scene), settled_grains());
    while (sim.time_s() < 0.01) sim.advance();
    const auto v = sim.snapshot().velocity_mps;
    double sum = 0.0;
    for (std::size_t i = 1; i < v.size(); i += 2) sum += v[i];
    return sum / double(v.size() / 2);
  };
  const double with_gas = mean_vy(small_scene());
  const double without_gas = mean_vy(small_scene({"gas.enabled=false"}));
  EXPECT_LT(without_gas, -0.5 * 9.81 * 0.01);
  EXPECT_GT(with_gas, 0.5 * without_gas);
}

namespace {

void expect_bit_identical_restart(const grt::Scene& scene) {
  grt::Simulation<Space> straight(scene, grt::SimulationPhysics::of(scene), settled_grains());
  for (int s = 0; s < 60; ++s) straight.advance();
  const std::string path = ::testing::TempDir() + "grt_restart_test.ckpt";
  grt::write_checkpoint(path, grt::checkpoint_of(straight.snapshot(), grt::scene_node_grid(scene), scene));
  for (int s = 0; s < 60; ++s) straight.advance();

  const grt::CheckpointState checkpoint = grt::read_checkpoint(path);
  std::remove(path.c_str());
  const grt::Scene restored_scene = grt::parse_scene(checkpoint.scene_toml, path);
  ASSERT_EQ(restored_scene, scene);
  grt::Simulation<Space> restarted(restored_scene, grt::SimulationPhysics::of(restored_scene),
                                   grt::snapshot_of(checkpoint));
  for (int s = 0; s < 60; ++s) restarted.advance();
  const auto a = straight.snapshot(), b = restarted.snapshot();
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.position_m, b.position_m);
  EXPECT_EQ(a.velocity_mps, b.velocity_mps);
  EXPECT_EQ(a.angular_velocity_radps, b.angular_velocity_radps);
  EXPECT_EQ(a.contacts.tangential_impulse_Ns, b.contacts.tangential_impulse_Ns);
  EXPECT_EQ(a.overpressure_Pa, b.overpressure_Pa);
  EXPECT_EQ(a.slot_order, b.slot_order);
}

/// Grain and wall friction: the spins and tangential impulses are state too.
const std::vector<std::string> with_friction = {"contacts.friction=0.3", "contacts.wall_friction=0.2"};

}  // namespace

TEST(Simulation, RestartFromCheckpointFileIsBitIdentical) {
  expect_bit_identical_restart(small_scene());
}

TEST(Simulation, RestartBetweenTwoSortsOfTheGrainsIsBitIdentical) {
  // Sorted at steps 0, 7, …, 56 and 63: the checkpoint at step 60 holds an order the state
  // then cannot tell, and the warm-start contacts by grain number.
  expect_bit_identical_restart(small_scene({"grains.sort_interval_steps=7"}));
}

TEST(Simulation, RestartWithFrictionBetweenTwoSortsIsBitIdentical) {
  std::vector<std::string> keys = with_friction;
  keys.push_back("grains.sort_interval_steps=7");
  const grt::Scene scene = small_scene(keys);
  expect_bit_identical_restart(scene);
  grt::Simulation<Space> sim(scene, grt::SimulationPhysics::of(scene), settled_grains());
  for (int s = 0; s < 60; ++s) sim.advance();
  const grt::SimulationSnapshot spun = sim.snapshot();
  ASSERT_EQ(spun.angular_velocity_radps.size(), spun.diameter_m.size());
  EXPECT_GT(*std::max_element(spun.angular_velocity_radps.begin(), spun.angular_velocity_radps.end()), 0.0)
      << "a falling frictional packing sets grains spinning";
}

TEST(Simulation, ASnapshotWithoutSpinsContinuesWithEveryGrainAtRestInRotation) {
  // A checkpoint of version 1 (or of a frictionless run) has no angular velocities: ω = 0.
  const grt::Scene frictionless = small_scene(), frictional = small_scene(with_friction);
  grt::Simulation<Space> dry(frictionless, grt::SimulationPhysics::of(frictionless), settled_grains());
  for (int s = 0; s < 20; ++s) dry.advance();
  const grt::SimulationSnapshot without_spins = dry.snapshot();
  ASSERT_TRUE(without_spins.angular_velocity_radps.empty());
  grt::Simulation<Space> continued(frictional, grt::SimulationPhysics::of(frictional), without_spins);
  const std::vector<grt::Real> spins = continued.angular_velocity_rows_radps();
  EXPECT_TRUE(std::all_of(spins.begin(), spins.end(), [](grt::Real w) { return w == 0; }));
  continued.advance();  // and goes on
  EXPECT_EQ(continued.snapshot().angular_velocity_radps.size(), without_spins.diameter_m.size());
}

namespace {

std::vector<int> numbers_up_to(std::size_t n) {
  std::vector<int> numbers(n);
  for (std::size_t g = 0; g < n; ++g) numbers[g] = int(g);
  return numbers;
}

}  // namespace

TEST(Simulation, SortingTheGrainsChangesOnlyTheOrderOfSums) {
  // The same run with and without sorting, compared grain by grain: sums over contacts and nodes
  // in another order round differently, and so the runs differ by round-off after 30 steps,
  // however the solves are capped; a lost warm start or a grain under another number would be
  // orders of magnitude more. Each grain keeps its number in the snapshot.
  const grt::Scene unsorted = small_scene({"grains.sort_interval_steps=0"});
  const grt::Scene sorted = small_scene({"grains.sort_interval_steps=4"});
  grt::Simulation<Space> a(unsorted, grt::SimulationPhysics::of(unsorted), settled_grains());
  grt::Simulation<Space> b(sorted, grt::SimulationPhysics::of(sorted), settled_grains());
  for (int s = 0; s < 30; ++s) a.advance(), b.advance();
  const auto sa = a.snapshot(), sb = b.snapshot();
  EXPECT_EQ(sa.slot_order, numbers_up_to(sa.diameter_m.size()));
  EXPECT_NE(sb.slot_order, sa.slot_order) << "the settled packing is in lattice order, not in cell order";
  EXPECT_EQ(sa.diameter_m, sb.diameter_m);
  double largest_m = 0.0;
  for (std::size_t k = 0; k < sa.position_m.size(); ++k)
    largest_m = std::max(largest_m, std::abs(double(sa.position_m[k]) - double(sb.position_m[k])));
  // 1 000 units in the last place of a coordinate of the cell's size (measured: a few).
  EXPECT_LT(largest_m, 1e3 * std::numeric_limits<grt::Real>::epsilon() * unsorted.cell.height_m);
  std::printf("largest position difference after 30 steps: %.3g m\n", largest_m);
}

TEST(Simulation, ASnapshotWhoseSlotOrderIsNoOrderIsAClearError) {
  grt::Simulation<Space> sim(small_scene(), grt::SimulationPhysics::of(small_scene()), settled_grains());
  grt::SimulationSnapshot s = sim.snapshot();
  s.slot_order[1] = s.slot_order[0];  // grain 0 twice, another grain nowhere
  EXPECT_THROW(grt::Simulation<Space>(small_scene(), grt::SimulationPhysics::of(small_scene()), s),
               std::invalid_argument);
  s.slot_order.pop_back();
  EXPECT_THROW(grt::Simulation<Space>(small_scene(), grt::SimulationPhysics::of(small_scene()), s),
               std::invalid_argument);
}

TEST(Simulation, ACheckpointOfARealRunPassesTheValueChecksOfAFileReadBack) {
  // The checks on files read back must accept every state a run writes: settled grains in
  // contact with each other and the top wall, warm-start impulses, the gas fields of a step.
  const grt::Scene scene = small_scene();
  grt::Simulation<Space> sim(scene, grt::SimulationPhysics::of(scene), settled_grains());
  for (int s = 0; s < 30; ++s) sim.advance();
  const grt::CheckpointState checkpoint = grt::checkpoint_of(sim.snapshot(), grt::scene_node_grid(scene), scene);
  ASSERT_GT(checkpoint.contact_keys.size(), checkpoint.grain_count()) << "a packing has more contacts than grains";
  EXPECT_NO_THROW(grt::check_snapshot_values(checkpoint, scene, "run.ckpt", grt::SnapshotUse::restart));
  EXPECT_NO_THROW(grt::check_snapshot_values(checkpoint, scene, "run.ckpt", grt::SnapshotUse::packing));
}

TEST(Simulation, GasOffSnapshotContinuesWithTheGasAtAmbientPressure) {
  // A dry run's snapshot has no gas fields; continued with the gas on (a restart with
  // --set gas.enabled=true), the gas starts at P0 and conserves its content from there.
  const grt::Scene scene = small_scene({"pressure.tolerance=1e-12"});
  grt::Simulation<Space> dry(scene, {false, 0.0, -9.81}, settled_grains());
  for (int s = 0; s < 20; ++s) dry.advance();
  grt::Simulation<Space> wet(scene, grt::SimulationPhysics::of(scene), dry.snapshot());
  ASSERT_NE(wet.gas(), nullptr);
  EXPECT_EQ(grt::test::max_abs_overpressure_Pa(wet.snapshot()), 0.0);
  wet.advance();
  const double initial = wet.gas()->gas_content();
  for (int s = 0; s < 20; ++s) wet.advance();
  EXPECT_NEAR(wet.gas()->gas_content() / initial, 1.0, 1e-9);
  EXPECT_GT(grt::test::max_abs_overpressure_Pa(wet.snapshot()), 0.0);  // the falling grains press the gas
}

TEST(Simulation, SnapshotOfAnotherGridIsAClearError) {
  grt::Simulation<Space> sim(small_scene(), grt::SimulationPhysics::of(small_scene()), settled_grains());
  sim.advance();
  const grt::Scene finer = small_scene({"gas.grid_spacing_d=2"});
  try {
    grt::Simulation<Space> restarted(finer, grt::SimulationPhysics::of(finer), sim.snapshot());
    FAIL() << "restored gas fields onto another grid";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("do not fit the scene's grid"), std::string::npos) << e.what();
  }
}

TEST(SimulationDeterminism, SerialAndDefaultSpaceAgreeBitwise) {
  const grt::Scene scene = small_scene();
  EXPECT_EQ(run_positions<grt::test::SerialSpace>(scene, 30), run_positions<grt::test::DefaultSpace>(scene, 30));
}

TEST(SimulationDeterminism, SerialAndDefaultSpaceAgreeBitwiseWithFriction) {
  const grt::Scene scene = small_scene(with_friction);
  EXPECT_EQ(run_positions<grt::test::SerialSpace>(scene, 30), run_positions<grt::test::DefaultSpace>(scene, 30));
}

namespace {

/// Three grains at rest in the middle of the small cell, grain 1 moving up at `speed_mps`, the
/// step at time.dt_min_s.
grt::SimulationSnapshot three_grains(const grt::Scene& scene, double speed_mps) {
  grt::SimulationSnapshot s;
  s.next_dt_s = scene.time.dt_min_s;
  s.position_m = {1.0e-3, 1.5e-3, 1.5e-3, 1.5e-3, 2.0e-3, 1.5e-3};
  s.velocity_mps = {0.0, 0.0, 0.0, speed_mps, 0.0, 0.0};
  s.diameter_m = {140e-6, 140e-6, 140e-6};
  return s;
}

}  // namespace

TEST(TimeStepControl, SaysWhichLimitHoldsTheStepAtItsFloor) {
  // dt in [1e-7, 1e-4] s, 0.2 d per step of the fastest grain
  const grt::Scene scene = small_scene({"time.step_limit=\"fastest_grain\""});
  const double d_min = 140e-6;
  const grt::TimeStepControl control(scene.time, d_min, 0.0);
  const double dt_min = scene.time.dt_min_s;
  const grt::ContactSolveSummary converged{true, 0.0};
  // 0.2 · 140 µm at 600 m/s asks for 4.7e-8 s, below the floor.
  const grt::NextStep fast = control.next_step(1e-5, {600.0, 600.0}, converged);
  EXPECT_EQ(fast.dt_s, dt_min);
  EXPECT_NE(fast.held_at_dt_min_by.find("displacement limit"), std::string::npos) << fast.held_at_dt_min_by;
  // A capped solve that leaves overlaps beyond time.growth_max_violation_d keeps a step at the
  // floor from growing ...
  const double violation_limit_m = scene.time.growth_max_violation_d * d_min;
  const grt::NextStep stuck = control.next_step(dt_min, {0.01, 0.01}, {false, 2.0 * violation_limit_m});
  EXPECT_EQ(stuck.dt_s, dt_min);
  EXPECT_NE(stuck.held_at_dt_min_by.find("contacts.max_iterations"), std::string::npos) << stuck.held_at_dt_min_by;
  // ... one that leaves less lets it grow, as a converged one does; slow grains leave it where
  // the growth puts it.
  EXPECT_EQ(control.next_step(dt_min, {0.01, 0.01}, {false, 0.5 * violation_limit_m}).dt_s, 1.25 * dt_min);
  EXPECT_EQ(control.next_step(dt_min, {0.01, 0.01}, converged).dt_s, 1.25 * dt_min);
  EXPECT_TRUE(control.next_step(dt_min, {0.01, 0.01}, converged).held_at_dt_min_by.empty());
  // A scene whose floor is also its ceiling asks for that step; a fixed step is never held.
  // A speed that grew in the step is extrapolated by that growth: tenfold in the step, the limit
  // is that of ten times the speed.
  EXPECT_DOUBLE_EQ(control.next_step(1e-5, {0.1, 1.0}, converged).dt_s, 0.2 * d_min / 10.0);
  EXPECT_DOUBLE_EQ(control.next_step(1e-5, {1.0, 0.1}, converged).dt_s, std::min(1.25e-5, 0.2 * d_min / 0.1));
  const grt::TimeStepControl pinned(small_scene({"time.dt_max_s=1e-7", "time.dt_s=1e-7"}).time, d_min, 0.0);
  EXPECT_TRUE(pinned.next_step(dt_min, {600.0, 600.0}, {false, 1.0}).held_at_dt_min_by.empty());
  const grt::TimeStepControl fixed(small_scene({"time.dt_mode=\"fixed\""}).time, d_min, 0.0);
  EXPECT_TRUE(fixed.next_step(2e-5, {600.0, 600.0}, {false, 1.0}).held_at_dt_min_by.empty());
}

TEST(TimeStepControl, TheClosingSpeedLimitBoundsWhatGrainsWithinReachCloseAndTheFastestGrainTheFarGap) {
  const grt::Scene scene = small_scene({"time.dt_max_s=1"});  // 0.2 d per step, the closing-speed limit
  const double d_min = 140e-6, far_gap_m = 2.0 * d_min;
  const grt::TimeStepControl control(scene.time, d_min, far_gap_m);
  ASSERT_TRUE(control.uses_closing_speed());
  const grt::ContactSolveSummary converged{true, 0.0};
  // Grains within reach closing at 0.5 m/s may close 0.4 d in the step, while the fastest grain
  // at 1 m/s keeps within half the far gap.
  EXPECT_DOUBLE_EQ(control.next_step(1.0, {1.0, 1.0, 0.5}, converged).dt_s, 0.4 * d_min / 0.5);
  // A fast grain with nothing within reach: the far gap holds the step.
  EXPECT_DOUBLE_EQ(control.next_step(1.0, {10.0, 10.0, 0.1}, converged).dt_s, 0.5 * far_gap_m / 10.0);
  // Nothing closing and nothing moving: only the growth limits the step.
  EXPECT_DOUBLE_EQ(control.next_step(0.5, {0.0, 0.0, 0.0}, converged).dt_s, 0.625);
  // The fastest grain's growth in the step extrapolates the closing speed too; beyond 5 %, the
  // velocities are not taken to persist and the fastest grain's limit holds.
  EXPECT_DOUBLE_EQ(control.next_step(1.0, {0.98, 1.0, 0.5}, converged).dt_s, 0.4 * d_min / (0.5 / 0.98));
  EXPECT_DOUBLE_EQ(control.next_step(1.0, {0.1, 1.0, 0.5}, converged).dt_s, 0.2 * d_min / 10.0);
  // Held at the floor, the message names the closing speed.
  const grt::NextStep held = control.next_step(1e-7, {1.0, 1.0, 1000.0}, converged);
  EXPECT_EQ(held.dt_s, scene.time.dt_min_s);
  EXPECT_NE(held.held_at_dt_min_by.find("close at up to 1e+03 m/s"), std::string::npos) << held.held_at_dt_min_by;
}

TEST(Simulation, AClusterMovingAsOneIsNotHeldByItsSpeedButAPairClosingIs) {
  // Ten touching grains in a row at mid-height moving at 0.5 m/s to the right, gas and gravity
  // off: the fastest-grain limit keeps 0.2 d per step, 5.6e-5 s; nothing closes, so the
  // closing-speed limit lets the step grow to dt_max (1e-4 s), and the row stays a row.
  grt::Scene scene = small_scene({"gas.enabled=false", "gravity.y_m_s2=-1e-9", "time.dt_s=2e-5"});
  grt::SimulationSnapshot row;
  row.next_dt_s = scene.time.dt_s;
  for (int i = 0; i < 10; ++i) {
    row.position_m.insert(row.position_m.end(), {grt::Real(0.5e-3 + 140e-6 * i), grt::Real(2e-3)});
    row.velocity_mps.insert(row.velocity_mps.end(), {grt::Real(0.5), grt::Real(0.0)});
    row.diameter_m.push_back(grt::Real(140e-6));
  }
  for (const char* limit : {"closing_speed", "fastest_grain"}) {
    const grt::Scene s = small_scene({"gas.enabled=false", "gravity.y_m_s2=-1e-9", "time.dt_s=2e-5",
                                      std::string("time.step_limit=\"") + limit + "\""});
    grt::Simulation<Space> sim(s, grt::SimulationPhysics::of(s), row);
    for (int k = 0; k < 12; ++k) sim.advance();
    const double expected_dt_s = std::string(limit) == "closing_speed" ? 1e-4 : 0.2 * 140e-6 / 0.5;
    EXPECT_NEAR(sim.next_dt_s(), expected_dt_s, 1e-3 * expected_dt_s) << limit;
    EXPECT_LT(sim.contacts().max_overlap_m(), 1e-9) << limit;
  }
  // Two grains closing at 1 m/s, 2 d apart: the step closes at most 0.4 d of their gap, and
  // they meet without overlapping beyond the contact tolerance.
  grt::SimulationSnapshot pair;
  pair.next_dt_s = scene.time.dt_s;
  pair.position_m = {grt::Real(1.3e-3), grt::Real(2e-3), grt::Real(1.3e-3 + 3 * 140e-6), grt::Real(2e-3)};
  pair.velocity_mps = {grt::Real(0.5), grt::Real(0.0), grt::Real(-0.5), grt::Real(0.0)};
  pair.diameter_m = {grt::Real(140e-6), grt::Real(140e-6)};
  grt::Simulation<Space> sim(scene, grt::SimulationPhysics::of(scene), pair);
  for (int k = 0; k < 20; ++k) {
    const grt::StepReport r = sim.advance();
    EXPECT_LE(r.next_dt_s, 0.4 * 140e-6 / r.max_closing_speed_mps * (1 + 1e-12)) << "step " << r.step;
    EXPECT_LT(r.max_overlap_m, 1e-3 * 140e-6) << "step " << r.step;
  }
}

TEST(Simulation, AStepHeldAtItsFloorFailsAfterMaxStepsAtDtMinNamingTheLimitAndTheGrain) {
  // Grain 1 at 300 m/s: the displacement limit asks for 4.7e-8 s < dt_min = 1e-7 s every step
  // (it moves 0.2 d per step, far from any wall and grain in 4 steps).
  const grt::Scene scene = small_scene(
      {"gas.enabled=false", "time.max_steps_at_dt_min=4", "time.dt_s=1e-7", "time.step_limit=\"fastest_grain\""});
  grt::Simulation<Space> sim(scene, grt::SimulationPhysics::of(scene), three_grains(scene, 300.0));
  for (int s = 0; s < 3; ++s) ASSERT_NO_THROW(sim.advance()) << "step " << s + 1;
  try {
    sim.advance();
    FAIL() << "4 steps held at dt_min did not stop the run";
  } catch (const grt::SimulationError& error) {
    const std::string what = error.what();
    EXPECT_EQ(error.step(), 4);
    EXPECT_EQ(error.quantity(), "time step collapsed");
    for (const char* part : {"time.dt_min_s = 1e-07 s for 4 steps in a row", "time.max_displacement_d",
                             "moves at 300 m/s", "the fastest grain is 1 at"})
      EXPECT_NE(what.find(part), std::string::npos) << part << " not in: " << what;
  }
}

TEST(Simulation, AnImpactThatHoldsTheStepAtItsFloorBrieflyLetsTheRunGoOn) {
  // Grain 1 at 300 m/s, 50 µm below the top wall: held at dt_min while it flies (0.2 d per
  // step), then the perfectly inelastic wall stops it and the step grows again; with a bound of
  // 3 steps in a row the run goes on.
  const grt::Scene scene = small_scene(
      {"gas.enabled=false", "time.max_steps_at_dt_min=3", "time.dt_s=1e-7", "time.step_limit=\"fastest_grain\""});
  grt::SimulationSnapshot start = three_grains(scene, 300.0);
  start.position_m[3] = scene.cell.height_m - 70e-6 - 50e-6;
  grt::Simulation<Space> sim(scene, grt::SimulationPhysics::of(scene), start);
  EXPECT_EQ(sim.advance().next_dt_s, scene.time.dt_min_s) << "the flight holds the step at its floor";
  for (int s = 1; s < 20; ++s) ASSERT_NO_THROW(sim.advance()) << "step " << s + 1;
  EXPECT_GT(sim.next_dt_s(), scene.time.dt_min_s);
}
