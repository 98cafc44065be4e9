#include "solver/model/simulation_checkpoint.hpp"

namespace grt {

CheckpointState checkpoint_of(const SimulationSnapshot& s, const NodeGrid& grid, const Scene& scene) {
  const bool gas = !s.overpressure_Pa.empty();
  CheckpointState c;
  c.step = s.step;
  c.time_s = s.time_s;
  c.dt_s = s.next_dt_s;
  c.last_dt_s = s.last_dt_s;
  c.position_m = s.position_m;
  c.velocity_mps = s.velocity_mps;
  c.diameter_m = s.diameter_m;
  c.angular_velocity_radps = s.angular_velocity_radps;
  c.grain_slot_order.assign(s.slot_order.begin(), s.slot_order.end());
  c.contact_keys = s.contacts.key;
  c.contact_impulses = s.contacts.impulse_Ns;
  c.contact_tangential_impulses = s.contacts.tangential_impulse_Ns;
  c.contact_colours.assign(s.contacts.colour.begin(), s.contacts.colour.end());
  c.grid_nx = gas ? grid.nx : 0;
  c.grid_ny = gas ? grid.ny : 0;
  c.pressure_pa = s.overpressure_Pa;
  c.solid_fraction = s.solid_fraction;
  c.rng_state = {scene.grains.seed};  // the only randomness is the seeded initial placement
  c.scene_toml = to_toml(scene);
  return c;
}

SimulationSnapshot snapshot_of(const CheckpointState& c) {
  SimulationSnapshot s;
  s.step = c.step;
  s.time_s = c.time_s;
  s.next_dt_s = c.dt_s;
  s.last_dt_s = c.last_dt_s;
  s.position_m = c.position_m;
  s.velocity_mps = c.velocity_mps;
  s.diameter_m = c.diameter_m;
  s.angular_velocity_radps = c.angular_velocity_radps;
  s.slot_order.assign(c.grain_slot_order.begin(), c.grain_slot_order.end());
  s.contacts.key = c.contact_keys;
  s.contacts.impulse_Ns = c.contact_impulses;
  s.contacts.tangential_impulse_Ns = c.contact_tangential_impulses;
  s.contacts.colour.assign(c.contact_colours.begin(), c.contact_colours.end());
  s.overpressure_Pa = c.pressure_pa;
  s.solid_fraction = c.solid_fraction;
  return s;
}

}  // namespace grt
