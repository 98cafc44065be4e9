#include "solver/io/snapshot_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "solver/io/file_io.hpp"

namespace grt {
namespace {

/// The contact solver's key of a contact, as the checkpoint format documents it
/// (kernels/contact_detection.hpp): the first grain i in the high 32 bits; in the low ones, as
/// an unsigned number, the second grain j > i or a wall, coded 2³² − 4 + w (w = 0..3: left,
/// right, bottom, top).
constexpr std::uint32_t first_wall_code = std::numeric_limits<std::uint32_t>::max() - 3u;

/// The two members a key names, whether or not they exist.
struct ContactMembers {
  std::uint64_t first;
  std::uint32_t second;
  bool is_wall() const { return second >= first_wall_code; }
  /// "(i, j)" or "(i, top wall)".
  std::string describe() const {
    static const char* const walls[] = {"left wall", "right wall", "bottom wall", "top wall"};
    return "(" + std::to_string(first) + ", " +
           (is_wall() ? std::string(walls[second - first_wall_code]) : std::to_string(second)) + ")";
  }
};

ContactMembers members_of(std::int64_t key) {
  return {std::uint64_t(key) >> 32, std::uint32_t(std::uint64_t(key) & 0xffffffffu)};
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

std::string element(const std::string& dataset, std::size_t index) {
  return dataset + "[" + std::to_string(index) + "]";
}

/// Element k of a row-major (ny, nx) field, as [row, column].
std::string node_element(const std::string& dataset, std::size_t k, int nx) {
  return dataset + "[" + std::to_string(k / std::size_t(nx)) + ", " + std::to_string(k % std::size_t(nx)) + "]";
}

/// Checks one file's values; every failure names the file and the object.
class SnapshotChecker {
 public:
  SnapshotChecker(const CheckpointState& state, const Scene& scene, const std::string& path)
      : s_(state), scene_(scene), path_(path) {}

  void attributes(SnapshotUse use) const {
    if (s_.step < 0) reject("attribute step", std::to_string(s_.step) + ", expected the steps completed, >= 0");
    if (!(std::isfinite(s_.time_s) && s_.time_s >= 0.0))
      reject("attribute time_s", number(s_.time_s) + " s, expected a finite time >= 0");
    const bool restart = use == SnapshotUse::restart;
    if (!(std::isfinite(s_.dt_s) && (restart ? s_.dt_s > 0.0 : s_.dt_s >= 0.0)))
      reject("attribute dt_s",
             number(s_.dt_s) + " s, expected a finite step " + (restart ? "> 0 to continue with" : ">= 0"));
    if (!(std::isfinite(s_.last_dt_s) && s_.last_dt_s >= 0.0))
      reject("attribute last_dt_s", number(s_.last_dt_s) + " s, expected a finite step >= 0");
  }

  void diameters() const {
    const double mean = scene_.grains.diameter_m, p = scene_.grains.polydispersity;
    const double low = mean * (1.0 - p), high = mean * (1.0 + p);
    // Diameters are drawn in double and stored as Real: one rounding, at most half an epsilon.
    const double slack = std::numeric_limits<Real>::epsilon();
    for (std::size_t i = 0; i < s_.diameter_m.size(); ++i) {
      const double d = double(s_.diameter_m[i]);
      if (!(std::isfinite(d) && d > 0.0))
        reject(element("/grains/diameter_m", i), number(d) + " m, expected a finite diameter > 0");
      if (d < low * (1.0 - slack) || d > high * (1.0 + slack))
        reject(element("/grains/diameter_m", i), number(d) + " m, outside [" + number(low) + ", " + number(high) +
                                                     "] m of the scene (grains.diameter_m = " + number(mean) +
                                                     ", grains.polydispersity = " + number(p) + ")");
    }
  }

  /// After diameters(): a grain may overlap a wall as much as a step accepts.
  void positions() const {
    const double width = scene_.cell.width_m, height = scene_.cell.height_m;
    const double max_overlap_m = scene_.contacts.max_overlap_d * scene_.grains.diameter_m;
    for (std::size_t i = 0; i < s_.grain_count(); ++i) {
      const double x = double(s_.position_m[2 * i]), y = double(s_.position_m[2 * i + 1]);
      const std::string where = "(" + number(x) + ", " + number(y) + ") m";
      if (!(std::isfinite(x) && std::isfinite(y)))
        reject(element("/grains/position_m", i), where + ", expected finite coordinates");
      const double margin = std::max(0.0, 0.5 * double(s_.diameter_m[i]) - max_overlap_m);
      if (x < margin || x > width - margin || y < margin || y > height - margin)
        reject(element("/grains/position_m", i),
               "grain of diameter " + number(double(s_.diameter_m[i])) + " m at " + where +
                   " is outside the cell [0, " + number(width) + "] x [0, " + number(height) +
                   "] m of the scene (a grain may overlap a wall by contacts.max_overlap_d = " +
                   number(scene_.contacts.max_overlap_d) + " d at most)");
    }
  }

  void velocities() const {
    for (std::size_t i = 0; i < s_.grain_count(); ++i) {
      const double vx = double(s_.velocity_mps[2 * i]), vy = double(s_.velocity_mps[2 * i + 1]);
      if (!(std::isfinite(vx) && std::isfinite(vy)))
        reject(element("/grains/velocity_mps", i),
               "(" + number(vx) + ", " + number(vy) + ") m/s, expected finite components");
    }
    for (std::size_t i = 0; i < s_.angular_velocity_radps.size(); ++i) {
      const double omega = double(s_.angular_velocity_radps[i]);
      if (!std::isfinite(omega))
        reject(element("/grains/angular_velocity_radps", i), number(omega) + " rad/s, expected a finite value");
    }
  }

  void contacts() const {
    const auto& keys = s_.contact_keys;
    for (std::size_t c = 0; c < keys.size(); ++c) {
      if (!names_existing_members(keys[c]))
        reject(element("/contacts/keys", c),
               std::to_string(keys[c]) + " " + members_of(keys[c]).describe() + " names no contact of the " +
                   std::to_string(s_.grain_count()) +
                   " grains (expected grain i in the high 32 bits, a grain j > i or a wall in the low ones)");
      if (c > 0 && keys[c] <= keys[c - 1])
        reject(element("/contacts/keys", c), std::to_string(keys[c]) + " " + members_of(keys[c]).describe() +
                                                 " after " + std::to_string(keys[c - 1]) + " " +
                                                 members_of(keys[c - 1]).describe() +
                                                 ", expected strictly increasing keys (sorted, none twice)");
    }
    for (std::size_t c = 0; c < s_.contact_impulses.size(); ++c) {
      const double impulse = s_.contact_impulses[c];
      if (!(std::isfinite(impulse) && impulse >= 0.0))
        reject(element("/contacts/impulses", c), number(impulse) + " N s, expected a finite impulse >= 0");
    }
    // Of either sign: the direction of t = (−n_y, n_x) decides it.
    for (std::size_t c = 0; c < s_.contact_tangential_impulses.size(); ++c) {
      const double impulse = s_.contact_tangential_impulses[c];
      if (!std::isfinite(impulse))
        reject(element("/contacts/tangential_impulses", c), number(impulse) + " N s, expected a finite impulse");
    }
    // A colour of the palette 0 .. (contacts sharing a grain), so below the contact count; two
    // adjacent contacts with one colour are mended by the next colouring (colour_contacts).
    for (std::size_t c = 0; c < s_.contact_colours.size(); ++c) {
      const std::int32_t colour = s_.contact_colours[c];
      if (colour < 0 || std::size_t(colour) >= keys.size())
        reject(element("/contacts/colours", c),
               std::to_string(colour) + ", expected a colour in [0, " + std::to_string(keys.size()) + ")");
    }
  }

  void gas() const {
    const double p0 = scene_.gas.initial_pressure_Pa;
    for (std::size_t k = 0; k < s_.pressure_pa.size(); ++k) {
      const double pressure = p0 + s_.pressure_pa[k];
      if (!(std::isfinite(pressure) && pressure > 0.0))
        reject(node_element("/gas/pressure_pa", k, s_.grid_nx),
               "overpressure " + number(s_.pressure_pa[k]) + " Pa, so the pressure P0 + p' is " + number(pressure) +
                   " Pa, expected finite and > 0 (P0 = gas.initial_pressure_Pa = " + number(p0) + " Pa)");
    }
    for (std::size_t k = 0; k < s_.solid_fraction.size(); ++k) {
      const double rho = double(s_.solid_fraction[k]);
      if (!(rho >= 0.0 && rho < 1.0))
        reject(node_element("/gas/solid_fraction", k, s_.grid_nx), number(rho) + ", expected a value in [0, 1)");
    }
  }

 private:
  bool names_existing_members(std::int64_t key) const {
    const ContactMembers m = members_of(key);
    const std::uint64_t n = s_.grain_count();
    return key >= 0 && m.first < n && (m.is_wall() || (m.second > m.first && m.second < n));
  }

  [[noreturn]] void reject(const std::string& object, const std::string& problem) const {
    throw FileError(path_ + ": " + object + ": " + problem);
  }

  const CheckpointState& s_;
  const Scene& scene_;
  const std::string& path_;
};

}  // namespace

void check_snapshot_values(const CheckpointState& state, const Scene& scene, const std::string& path, SnapshotUse use) {
  const SnapshotChecker check(state, scene, path);
  check.attributes(use);
  check.diameters();
  check.positions();
  check.velocities();
  check.contacts();
  check.gas();
}

}  // namespace grt
