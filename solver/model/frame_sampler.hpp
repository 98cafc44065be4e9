#pragma once
// Host copies of what an output frame holds: node fields (solid fraction and grain velocity
// smoothed at the grains' current positions, absolute pressure) and grain positions and
// velocities. Smoothing here runs only at the output cadence, so a scene with the gas off
// still gets its solid fraction in the output without paying for it every step.

#include <Kokkos_Core.hpp>

#include <vector>

#include "kernels/cell_binning.hpp"
#include "kernels/node_grid.hpp"
#include "kernels/particle_to_grid.hpp"
#include "solver/model/simulation.hpp"
#include "solver/scene/scene.hpp"

namespace grt {

struct HostFrame {
  std::vector<Real> solid_fraction;          ///< ny·nx
  std::vector<Real> grain_velocity_mps;      ///< ny·nx·2, (u_x, u_y) per node
  std::vector<double> pressure_Pa;           ///< ny·nx, absolute
  std::vector<Real> position_m;              ///< N·2
  std::vector<Real> velocity_mps;            ///< N·2
  std::vector<Real> angular_velocity_radps;  ///< N
};

template <class ExecSpace>
class FrameSampler {
 public:
  using Mem = typename ExecSpace::memory_space;
  explicit FrameSampler(const Scene& scene);

  const NodeGrid& grid() const { return grid_; }
  HostFrame sample(const Simulation<ExecSpace>& simulation);
  /// Only the solid fraction (for the analysis between output frames).
  std::vector<Real> solid_fraction(const Simulation<ExecSpace>& simulation);

 private:
  void smooth(const Simulation<ExecSpace>& simulation);

  Scene scene_;
  NodeGrid grid_;
  CellBins<Mem> bins_;
  SmoothedGrainFields<Mem> fields_;
};

}  // namespace grt
