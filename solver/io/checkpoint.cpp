#include "solver/io/checkpoint.hpp"

#include <stdexcept>

#include "solver/io/file_io.hpp"
#include "solver/io/hdf5_io.hpp"

namespace grt {
namespace {

constexpr const char* checkpoint_format_name = "grt-kokkos checkpoint";

void require_size(const std::string& name, std::size_t actual, std::size_t expected) {
  if (actual != expected)
    throw std::invalid_argument("checkpoint " + name + ": " + std::to_string(actual) + " values, expected " +
                                std::to_string(expected));
}

template <class T>
void write_array(h5::File& file, const std::string& name, const std::vector<T>& values, const h5::Shape& shape) {
  file.write<T>(name, values.data(), shape);
}

void write_state(h5::File& file, const CheckpointState& state) {
  file.set_attribute("/", "format", std::string(checkpoint_format_name));
  file.set_attribute<std::int32_t>("/", "checkpoint_format_version", checkpoint_format_version);
  file.set_attribute("/", "precision", std::string(precision_name));
  file.set_attribute<std::int64_t>("/", "step", state.step);
  file.set_attribute<double>("/", "time_s", state.time_s);
  file.set_attribute<double>("/", "dt_s", state.dt_s);
  file.set_attribute<double>("/", "last_dt_s", state.last_dt_s);
  file.set_attribute("/", "scene", state.scene_toml);

  const hsize_t n = state.grain_count();
  write_array(file, "/grains/position_m", state.position_m, {n, 2});
  write_array(file, "/grains/velocity_mps", state.velocity_mps, {n, 2});
  write_array(file, "/grains/diameter_m", state.diameter_m, {n});
  if (!state.angular_velocity_radps.empty())
    write_array(file, "/grains/angular_velocity_radps", state.angular_velocity_radps, {n});
  if (!state.grain_slot_order.empty()) write_array(file, "/grains/slot_order", state.grain_slot_order, {n});
  write_array(file, "/contacts/keys", state.contact_keys, {state.contact_keys.size()});
  write_array(file, "/contacts/impulses", state.contact_impulses, {state.contact_impulses.size()});
  if (!state.contact_tangential_impulses.empty())
    write_array(file, "/contacts/tangential_impulses", state.contact_tangential_impulses,
                {state.contact_tangential_impulses.size()});
  if (!state.contact_colours.empty())
    write_array(file, "/contacts/colours", state.contact_colours, {state.contact_colours.size()});
  write_array(file, "/gas/pressure_pa", state.pressure_pa, {hsize_t(state.grid_ny), hsize_t(state.grid_nx)});
  write_array(file, "/gas/solid_fraction", state.solid_fraction, {hsize_t(state.grid_ny), hsize_t(state.grid_nx)});
  write_array(file, "/rng/state", state.rng_state, {state.rng_state.size()});
}

/// Returns the file's checkpoint_format_version.
int check_header(const h5::File& file) {
  if (!file.has_attribute("/", "format") || file.string_attribute("/", "format") != checkpoint_format_name)
    file.fail("", "not a grt-kokkos checkpoint");
  const int version = file.attribute<std::int32_t>("/", "checkpoint_format_version");
  if (version < oldest_checkpoint_format_version || version > checkpoint_format_version)
    file.fail("", "checkpoint_format_version " + std::to_string(version) + ", this program reads " +
                      std::to_string(oldest_checkpoint_format_version) + " to " +
                      std::to_string(checkpoint_format_version));
  const std::string precision = file.string_attribute("/", "precision");
  if (precision != precision_name)
    file.fail("", "written in " + precision + " precision, this program is built for " + precision_name +
                      " (a restart would not continue bit for bit)");
  return version;
}

void require_shape(const h5::File& file, const std::string& name, const h5::Shape& expected) {
  if (file.shape(name) != expected) file.fail(name, "unexpected shape");
}

/// `version`: the file's checkpoint_format_version; version 1 has no friction datasets.
CheckpointState read_state(const h5::File& file, int version) {
  CheckpointState state;
  state.step = file.attribute<std::int64_t>("/", "step");
  state.time_s = file.attribute<double>("/", "time_s");
  state.dt_s = file.attribute<double>("/", "dt_s");
  state.last_dt_s = file.attribute<double>("/", "last_dt_s");
  state.scene_toml = file.string_attribute("/", "scene");

  state.diameter_m = file.read<Real>("/grains/diameter_m");
  const hsize_t n = state.diameter_m.size();
  require_shape(file, "/grains/position_m", {n, 2});
  require_shape(file, "/grains/velocity_mps", {n, 2});
  state.position_m = file.read<Real>("/grains/position_m");
  state.velocity_mps = file.read<Real>("/grains/velocity_mps");
  if (file.exists("/grains/slot_order")) state.grain_slot_order = file.read<std::int32_t>("/grains/slot_order");
  const bool friction = version >= 2;
  if (friction && file.exists("/grains/angular_velocity_radps")) {
    require_shape(file, "/grains/angular_velocity_radps", {n});
    state.angular_velocity_radps = file.read<Real>("/grains/angular_velocity_radps");
  }
  state.contact_keys = file.read<std::int64_t>("/contacts/keys");
  state.contact_impulses = file.read<double>("/contacts/impulses");
  if (file.exists("/contacts/colours")) state.contact_colours = file.read<std::int32_t>("/contacts/colours");
  if (friction && file.exists("/contacts/tangential_impulses"))
    state.contact_tangential_impulses = file.read<double>("/contacts/tangential_impulses");
  const h5::Shape pressure_shape = file.shape("/gas/pressure_pa");
  if (pressure_shape.size() != 2) file.fail("/gas/pressure_pa", "expected a 2-D dataset");
  state.grid_ny = int(pressure_shape[0]);
  state.grid_nx = int(pressure_shape[1]);
  state.pressure_pa = file.read<double>("/gas/pressure_pa");
  require_shape(file, "/gas/solid_fraction", pressure_shape);
  state.solid_fraction = file.read<Real>("/gas/solid_fraction");
  state.rng_state = file.read<std::uint64_t>("/rng/state");
  return state;
}

}  // namespace

void CheckpointState::validate() const {
  const std::size_t n = grain_count();
  require_size("position_m", position_m.size(), 2 * n);
  require_size("velocity_mps", velocity_mps.size(), 2 * n);
  if (!grain_slot_order.empty()) require_size("grain_slot_order", grain_slot_order.size(), n);
  if (!angular_velocity_radps.empty()) require_size("angular_velocity_radps", angular_velocity_radps.size(), n);
  require_size("contact_impulses", contact_impulses.size(), contact_keys.size());
  if (!contact_colours.empty()) require_size("contact_colours", contact_colours.size(), contact_keys.size());
  if (!contact_tangential_impulses.empty())
    require_size("contact_tangential_impulses", contact_tangential_impulses.size(), contact_keys.size());
  if (grid_nx < 0 || grid_ny < 0) throw std::invalid_argument("checkpoint grid size is negative");
  require_size("pressure_pa", pressure_pa.size(), std::size_t(grid_nx) * std::size_t(grid_ny));
  require_size("solid_fraction", solid_fraction.size(), std::size_t(grid_nx) * std::size_t(grid_ny));
}

void write_checkpoint(const std::string& path, const CheckpointState& state) {
  state.validate();
  std::vector<char> bytes;
  {
    h5::File file(path, h5::File::Mode::create_in_memory);
    write_state(file, state);
    bytes = file.image();
    file.close();
  }
  write_file_atomically(path, bytes.data(), bytes.size(), Durability::synced);
}

CheckpointState read_checkpoint(const std::string& path) {
  const h5::File file(path, h5::File::Mode::read_only);
  const int version = check_header(file);
  CheckpointState state = read_state(file, version);
  try {
    state.validate();
  } catch (const std::invalid_argument& error) {
    file.fail("", error.what());
  }
  return state;
}

}  // namespace grt
