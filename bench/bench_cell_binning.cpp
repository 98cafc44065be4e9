// Cell binning of a random dense packing (area fraction ~0.8) at 1e4, 1e5 and 1e6 grains, with
// cells of the largest diameter plus an alert distance of 0.1 d, as contact detection uses.

#include <Kokkos_Core.hpp>

#include "bandwidth.hpp"
#include "dense_packing.hpp"
#include "kernels/cell_binning.hpp"

namespace {

using grt::bench::Space;

void BM_BinGrains(benchmark::State& state) {
  const auto packing = grt::bench::random_dense_packing(state.range(0));
  const auto grid = grt::CellGrid::for_box(packing.width_m, packing.height_m,
                                           packing.largest_diameter_m + 0.1 * grt::bench::bench_diameter_m);
  grt::CellBins<Space::memory_space> bins;
  grt::bin_grains<Space>(packing.grains.position_m, grid, bins);  // allocates
  // What binning must move: read each position, write its cell and its place in the sorted
  // list, and write the offsets. The sort's own passes are the algorithm's overhead.
  const double n = double(packing.grains.size());
  const double bytes = n * (2 * sizeof(grt::Real) + 2 * sizeof(int)) + double(grid.cell_count() + 1) * sizeof(int);
  grt::bench::run_kernel(state, bytes, [&] { grt::bin_grains<Space>(packing.grains.position_m, grid, bins); });
  state.counters["cells"] = grid.cell_count();
  state.counters["area_fraction"] = packing.area_fraction;
}

}  // namespace

BENCHMARK(BM_BinGrains)->Arg(10000)->Arg(100000)->Arg(1000000)->UseManualTime()->Unit(benchmark::kMicrosecond);
