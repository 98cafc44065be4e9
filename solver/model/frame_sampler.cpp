#include "solver/model/frame_sampler.hpp"

#include "kernels/execution_spaces.hpp"
#include "solver/model/host_copy.hpp"

namespace grt {

template <class ExecSpace>
FrameSampler<ExecSpace>::FrameSampler(const Scene& scene)
    : scene_(scene), grid_(scene_node_grid(scene)), fields_(grid_) {}

template <class ExecSpace>
void FrameSampler<ExecSpace>::smooth(const Simulation<ExecSpace>& simulation) {
  bin_grains<ExecSpace>(simulation.grains().position_m, cells_between_nodes(grid_), bins_);
  smooth_grains_to_nodes<ExecSpace>(grid_, simulation.grains(), bins_, scene_.grains.diameter_m, fields_,
                                    scene_.gas.solid_fraction_conversion);
}

template <class ExecSpace>
std::vector<Real> FrameSampler<ExecSpace>::solid_fraction(const Simulation<ExecSpace>& simulation) {
  smooth(simulation);
  return to_host_rows<Real>(fields_.solid_fraction);
}

template <class ExecSpace>
HostFrame FrameSampler<ExecSpace>::sample(const Simulation<ExecSpace>& simulation) {
  smooth(simulation);
  HostFrame f;
  f.solid_fraction = to_host_rows<Real>(fields_.solid_fraction);
  const auto ux = to_host_rows<Real>(fields_.velocity_x_mps);
  const auto uy = to_host_rows<Real>(fields_.velocity_y_mps);
  f.grain_velocity_mps.resize(2 * ux.size());
  for (std::size_t k = 0; k < ux.size(); ++k)
    f.grain_velocity_mps[2 * k] = ux[k], f.grain_velocity_mps[2 * k + 1] = uy[k];
  const double ambient_Pa = scene_.gas.initial_pressure_Pa;
  if (simulation.gas()) {
    f.pressure_Pa = to_host_rows<double>(simulation.gas()->overpressure_Pa());
    for (double& p : f.pressure_Pa) p += ambient_Pa;
  } else {
    f.pressure_Pa.assign(grid_.node_count(), ambient_Pa);
  }
  f.position_m = simulation.position_rows_m();
  f.velocity_mps = simulation.velocity_rows_mps();
  f.angular_velocity_radps = simulation.angular_velocity_rows_radps();
  return f;
}

#define GRT_INSTANTIATE(Space) template class FrameSampler<Space>;
GRT_FOR_EACH_EXECUTION_SPACE(GRT_INSTANTIATE)
#undef GRT_INSTANTIATE

}  // namespace grt
