// Particle → grid smoothing and grid → particle interpolation against the triad, at 1e4, 1e5 and
// 1e6 grains. The scene: grains of d = 140 µm on a jittered hexagonal lattice at area fraction
// 0.8 filling the whole box (56:86, the paper's aspect ratio), node spacing Δ = 2.5 d, so ~6.4
// grains per cell. Grains are either in cell order (as after permute_rows, what the solver
// keeps) or shuffled (the worst case for memory locality). Binning is done once, outside the
// timed kernels.
//
// Bytes are the compulsory traffic, every array read or written once: a node gathers the grains
// of four cells, so each grain is read four times, but its neighbours read it from cache.

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "bandwidth.hpp"
#include "kernels/grid_to_particle.hpp"
#include "kernels/particle_to_grid.hpp"

namespace {

using Space = Kokkos::DefaultExecutionSpace;
using Mem = Space::memory_space;
using grt::Real;

constexpr double diameter_m = 140e-6;
constexpr double area_fraction = 0.8;
constexpr double width_per_height = 56.0 / 86.0;

struct Scene {
  grt::NodeGrid grid;
  grt::Grains<Mem> grains;
  grt::CellBins<Mem> bins;
};

// Lattice points of `columns` × `rows` at spacing s (rows s·√3/2 apart), jittered by ±3 % of s.
std::vector<double> hexagonal_points(int columns, int rows, double s, std::mt19937& rng) {
  std::uniform_real_distribution<double> jitter(-0.03 * s, 0.03 * s);
  std::vector<double> xy;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c) {
      xy.push_back((c + 0.5 + (r % 2 ? 0.25 : -0.25)) * s + jitter(rng));
      xy.push_back((r + 0.5) * s * std::sqrt(3.0) / 2 + jitter(rng));
    }
  return xy;
}

// Reorders the grains by cell, as the solver does from time to time, and rebins.
void put_in_cell_order(Scene& scene) {
  const auto permutation = scene.bins.sorted_grain;
  auto& g = scene.grains;
  g.position_m = grt::permute_rows<Space>(g.position_m, permutation);
  g.velocity_mps = grt::permute_rows<Space>(g.velocity_mps, permutation);
  g.diameter_m = grt::permute_rows<Space>(g.diameter_m, permutation);
  g.volume_m3 = grt::permute_rows<Space>(g.volume_m3, permutation);
  grt::bin_grains<Space>(g.position_m, scene.bins.grid, scene.bins);
}

Scene dense_scene(double target_grains, bool shuffled) {
  // Hexagonal packing at spacing s covers π d² / (2√3 s²) of the area.
  const double s = diameter_m * std::sqrt(grt::pi / (2 * std::sqrt(3.0) * area_fraction));
  const int rows = int(std::lround(std::sqrt(target_grains / (width_per_height * std::sqrt(3.0) / 2))));
  const int columns = int(std::lround(target_grains / rows));
  std::mt19937 rng(42);
  const auto xy = hexagonal_points(columns, rows, s, rng);
  const int n = columns * rows;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  if (shuffled) std::shuffle(order.begin(), order.end(), rng);

  Scene scene{
      grt::NodeGrid::for_cell(columns * s, rows * s * std::sqrt(3.0) / 2, 2.5 * diameter_m), grt::Grains<Mem>(n), {}};
  auto pos = Kokkos::create_mirror_view(scene.grains.position_m);
  auto vel = Kokkos::create_mirror_view(scene.grains.velocity_mps);
  std::uniform_real_distribution<double> speed(-0.1, 0.1);
  for (int k = 0; k < n; ++k) {
    pos(k, 0) = Real(xy[2 * order[k]]), pos(k, 1) = Real(xy[2 * order[k] + 1]);
    vel(k, 0) = Real(speed(rng)), vel(k, 1) = Real(speed(rng));
  }
  Kokkos::deep_copy(scene.grains.position_m, pos);
  Kokkos::deep_copy(scene.grains.velocity_mps, vel);
  Kokkos::deep_copy(scene.grains.diameter_m, Real(diameter_m));
  Kokkos::deep_copy(scene.grains.volume_m3, Real(grt::pi * diameter_m * diameter_m * diameter_m / 6));
  const auto cells = grt::cells_between_nodes(scene.grid);
  grt::bin_grains<Space>(scene.grains.position_m, cells, scene.bins);
  if (!shuffled) put_in_cell_order(scene);
  return scene;
}

void count_sizes(benchmark::State& state, const Scene& scene) {
  state.counters["grains"] = double(scene.grains.size());
  state.counters["nodes"] = double(scene.grid.node_count());
}

// Compulsory bytes of smoothing: per grain position, velocity, volume (and diameter for the area
// conversion) and its sorted index; per cell an offset; per node three fields written.
double smoothing_bytes(const Scene& scene, grt::SolidFractionConversion conversion) {
  const int reals_per_grain = conversion == grt::SolidFractionConversion::area ? 6 : 5;
  const double cells = double(grt::cells_between_nodes(scene.grid).cell_count()) + 1;
  return double(scene.grains.size()) * (reals_per_grain * sizeof(Real) + sizeof(int)) + cells * sizeof(int) +
         double(scene.grid.node_count()) * 3 * sizeof(Real);
}

void BM_Smoothing(benchmark::State& state, grt::SolidFractionConversion conversion) {
  const Scene scene = dense_scene(double(state.range(0)), state.range(1) != 0);
  const grt::SmoothedGrainFields<Mem> fields(scene.grid);
  grt::bench::run_kernel(state, smoothing_bytes(scene, conversion), [&] {
    grt::smooth_grains_to_nodes<Space>(scene.grid, scene.grains, scene.bins, diameter_m, fields, conversion);
  });
  count_sizes(state, scene);
}

void BM_SmoothMonolayer(benchmark::State& state) {
  BM_Smoothing(state, grt::SolidFractionConversion::monolayer_of_spheres);
}
void BM_SmoothArea(benchmark::State& state) {
  BM_Smoothing(state, grt::SolidFractionConversion::area);
}

// Compulsory bytes: P (double) read, two gradient components written, per node.
void BM_PressureGradient(benchmark::State& state) {
  const Scene scene = dense_scene(double(state.range(0)), false);
  grt::NodeFieldDouble<Mem> pressure("pressure", scene.grid.ny, scene.grid.nx);
  Kokkos::deep_copy(pressure, 101325.0);
  const grt::PressureGradient<Mem> gradient(scene.grid);
  grt::bench::run_kernel(state, double(scene.grid.node_count()) * (sizeof(double) + 2 * sizeof(Real)),
                         [&] { grt::pressure_gradient_at_nodes<Space>(scene.grid, pressure, gradient); });
  count_sizes(state, scene);
}

// Compulsory bytes: per grain position read and acceleration written; per node ∇P and ρ read.
void BM_GasAcceleration(benchmark::State& state) {
  const Scene scene = dense_scene(double(state.range(0)), state.range(1) != 0);
  const grt::SmoothedGrainFields<Mem> fields(scene.grid);
  grt::smooth_grains_to_nodes<Space>(scene.grid, scene.grains, scene.bins, diameter_m, fields);
  const grt::PressureGradient<Mem> gradient(scene.grid);
  Kokkos::deep_copy(gradient.x_pa_per_m, Real(10.0));
  Kokkos::deep_copy(gradient.y_pa_per_m, Real(-2000.0));
  typename grt::Grains<Mem>::Vector acceleration("acceleration", scene.grains.size());
  const double bytes =
      double(scene.grains.size()) * 4 * sizeof(Real) + double(scene.grid.node_count()) * 3 * sizeof(Real);
  grt::bench::run_kernel(state, bytes, [&] {
    grt::gas_acceleration<Space>(scene.grid, scene.grains.position_m, gradient, fields.solid_fraction, 1050.0, 1e-3,
                                 acceleration);
  });
  count_sizes(state, scene);
}

// (grains, shuffled?) pairs.
void grain_counts_and_orders(benchmark::internal::Benchmark* b) {
  for (const int shuffled : {0, 1})
    for (const int n : {10000, 100000, 1000000}) b->Args({n, shuffled});
  b->ArgNames({"N", "shuffled"});
}

}  // namespace

BENCHMARK(BM_SmoothMonolayer)->Apply(grain_counts_and_orders)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SmoothArea)->Apply(grain_counts_and_orders)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PressureGradient)
    ->ArgName("N")
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GasAcceleration)->Apply(grain_counts_and_orders)->UseManualTime()->Unit(benchmark::kMicrosecond);
