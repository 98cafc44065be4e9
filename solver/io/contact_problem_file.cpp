#include "solver/io/contact_problem_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "solver/io/file_io.hpp"
#include "solver/io/hdf5_io.hpp"

namespace grt {
namespace {

constexpr const char* problem_format_name = "grt-kokkos contact problem";

void require_size(const std::string& name, std::size_t actual, std::size_t expected) {
  if (actual != expected)
    throw std::invalid_argument("contact problem " + name + ": " + std::to_string(actual) + " values, expected " +
                                std::to_string(expected));
}

std::string group_of(std::int64_t step) {
  char name[32];
  std::snprintf(name, sizeof name, "/step_%012lld", static_cast<long long>(step));
  return name;
}

/// A wall's second member is in [−4, −1] (kernels/contact_detection.hpp).
bool is_wall_member(std::int32_t second) {
  return second < 0;
}

/// The contacts each grain takes part in, in increasing contact index.
std::vector<std::vector<std::int32_t>> contacts_by_grain(const ContactProblem& p) {
  std::vector<std::vector<std::int32_t>> by_grain(p.grain_count());
  for (std::size_t c = 0; c < p.contact_count(); ++c) {
    by_grain[std::size_t(p.first[c])].push_back(std::int32_t(c));
    if (!is_wall_member(p.second[c])) by_grain[std::size_t(p.second[c])].push_back(std::int32_t(c));
  }
  return by_grain;
}

double sign_on(const ContactProblem& p, std::size_t c, std::int32_t grain) {
  return p.first[c] == grain ? 1.0 : -1.0;
}

template <class T>
void write_rows(h5::File& file, const std::string& name, const std::vector<T>& values, hsize_t width) {
  const hsize_t rows = width > 0 ? values.size() / width : 0;
  if (width == 1)
    file.write<T>(name, values.data(), {rows});
  else
    file.write<T>(name, values.data(), {rows, width});
}

void write_problem(h5::File& file, const ContactProblem& p) {
  const std::string g = group_of(p.step);
  file.create_group(g);
  file.set_attribute<std::int64_t>(g, "step", p.step);
  file.set_attribute<double>(g, "time_s", p.time_s);
  file.set_attribute<double>(g, "dt_s", p.dt_s);
  file.set_attribute<double>(g, "mean_diameter_m", p.mean_diameter_m);
  file.set_attribute<double>(g, "width_m", p.width_m);
  file.set_attribute<double>(g, "height_m", p.height_m);
  file.set_attribute<double>(g, "overlap_recovery", p.overlap_recovery);
  file.set_attribute<double>(g, "max_recovery_speed_mps", p.max_recovery_speed_mps);
  file.set_attribute<double>(g, "overlap_slop_m", p.overlap_slop_m);
  file.set_attribute<double>(g, "residual_tolerance_m", p.residual_tolerance_m);
  file.set_attribute<double>(g, "impact_tolerance_m", p.impact_tolerance_m);
  file.set_attribute<std::int32_t>(g, "max_iterations", p.max_iterations);
  file.set_attribute<std::int32_t>(g, "impact_max_iterations", p.impact_max_iterations);
  file.set_attribute(g, "scheme", p.scheme);
  file.set_attribute<double>(g, "jacobi_relaxation", p.jacobi_relaxation);
  file.set_attribute<double>(g, "gauss_seidel_relaxation", p.gauss_seidel_relaxation);
  file.set_attribute<std::int32_t>(g, "iterations", p.iterations);
  file.set_attribute<double>(g, "residual_m", p.residual_m);
  file.set_attribute<double>(g, "max_gap_violation_m", p.max_gap_violation_m);

  write_rows(file, g + "/grains/number", p.grain_number, 1);
  write_rows(file, g + "/grains/position_m", p.position_m, 2);
  write_rows(file, g + "/grains/free_velocity_mps", p.free_velocity_mps, 2);
  write_rows(file, g + "/grains/diameter_m", p.diameter_m, 1);
  write_rows(file, g + "/grains/inv_mass_per_kg", p.inv_mass_per_kg, 1);
  write_rows(file, g + "/contacts/first", p.first, 1);
  write_rows(file, g + "/contacts/second", p.second, 1);
  write_rows(file, g + "/contacts/normal", p.normal, 2);
  write_rows(file, g + "/contacts/gap_m", p.gap_m, 1);
  write_rows(file, g + "/contacts/inv_mass_sum_per_kg", p.inv_mass_sum_per_kg, 1);
  write_rows(file, g + "/contacts/target_gap_m", p.target_gap_m, 1);
  write_rows(file, g + "/contacts/free_rate_mps", p.free_rate_mps, 1);
  write_rows(file, g + "/contacts/warm_start_Ns", p.warm_start_Ns, 1);
  if (!p.start_colour.empty()) write_rows(file, g + "/contacts/start_colour", p.start_colour, 1);
  write_rows(file, g + "/contacts/solution_Ns", p.solution_Ns, 1);
  write_rows(file, g + "/contacts/solution_rate_mps", p.solution_rate_mps, 1);
  const DelassusCsr d = delassus_csr(p);
  write_rows(file, g + "/delassus/row_offset", d.row_offset, 1);
  write_rows(file, g + "/delassus/column", d.column, 1);
  write_rows(file, g + "/delassus/value", d.value, 1);
}

void check_header(const h5::File& file) {
  if (!file.has_attribute("/", "format") || file.string_attribute("/", "format") != problem_format_name)
    file.fail("", "not a grt-kokkos contact problem file");
  const int version = file.attribute<std::int32_t>("/", "contact_problem_format_version");
  if (version != contact_problem_format_version)
    file.fail("", "contact_problem_format_version " + std::to_string(version) + ", this program reads " +
                      std::to_string(contact_problem_format_version));
}

ContactProblem read_problem(const h5::File& file, const std::string& g) {
  ContactProblem p;
  p.step = file.attribute<std::int64_t>(g, "step");
  p.time_s = file.attribute<double>(g, "time_s");
  p.dt_s = file.attribute<double>(g, "dt_s");
  p.mean_diameter_m = file.attribute<double>(g, "mean_diameter_m");
  p.width_m = file.attribute<double>(g, "width_m");
  p.height_m = file.attribute<double>(g, "height_m");
  p.overlap_recovery = file.attribute<double>(g, "overlap_recovery");
  p.max_recovery_speed_mps = file.attribute<double>(g, "max_recovery_speed_mps");
  p.overlap_slop_m = file.attribute<double>(g, "overlap_slop_m");
  p.residual_tolerance_m = file.attribute<double>(g, "residual_tolerance_m");
  p.impact_tolerance_m = file.attribute<double>(g, "impact_tolerance_m");
  p.max_iterations = file.attribute<std::int32_t>(g, "max_iterations");
  p.impact_max_iterations = file.attribute<std::int32_t>(g, "impact_max_iterations");
  p.scheme = file.string_attribute(g, "scheme");
  p.jacobi_relaxation = file.attribute<double>(g, "jacobi_relaxation");
  p.gauss_seidel_relaxation = file.attribute<double>(g, "gauss_seidel_relaxation");
  p.iterations = file.attribute<std::int32_t>(g, "iterations");
  p.residual_m = file.attribute<double>(g, "residual_m");
  p.max_gap_violation_m = file.attribute<double>(g, "max_gap_violation_m");

  p.grain_number = file.read<std::int32_t>(g + "/grains/number");
  p.position_m = file.read<double>(g + "/grains/position_m");
  p.free_velocity_mps = file.read<double>(g + "/grains/free_velocity_mps");
  p.diameter_m = file.read<double>(g + "/grains/diameter_m");
  p.inv_mass_per_kg = file.read<double>(g + "/grains/inv_mass_per_kg");
  p.first = file.read<std::int32_t>(g + "/contacts/first");
  p.second = file.read<std::int32_t>(g + "/contacts/second");
  p.normal = file.read<double>(g + "/contacts/normal");
  p.gap_m = file.read<double>(g + "/contacts/gap_m");
  p.inv_mass_sum_per_kg = file.read<double>(g + "/contacts/inv_mass_sum_per_kg");
  p.target_gap_m = file.read<double>(g + "/contacts/target_gap_m");
  p.free_rate_mps = file.read<double>(g + "/contacts/free_rate_mps");
  p.warm_start_Ns = file.read<double>(g + "/contacts/warm_start_Ns");
  if (file.exists(g + "/contacts/start_colour")) p.start_colour = file.read<std::int32_t>(g + "/contacts/start_colour");
  p.solution_Ns = file.read<double>(g + "/contacts/solution_Ns");
  p.solution_rate_mps = file.read<double>(g + "/contacts/solution_rate_mps");
  return p;
}

}  // namespace

void ContactProblem::validate() const {
  const std::size_t n = grain_count(), m = contact_count();
  require_size("grain_number", grain_number.size(), n);
  require_size("position_m", position_m.size(), 2 * n);
  require_size("free_velocity_mps", free_velocity_mps.size(), 2 * n);
  require_size("inv_mass_per_kg", inv_mass_per_kg.size(), n);
  require_size("second", second.size(), m);
  require_size("normal", normal.size(), 2 * m);
  require_size("gap_m", gap_m.size(), m);
  require_size("inv_mass_sum_per_kg", inv_mass_sum_per_kg.size(), m);
  require_size("target_gap_m", target_gap_m.size(), m);
  require_size("free_rate_mps", free_rate_mps.size(), m);
  require_size("warm_start_Ns", warm_start_Ns.size(), m);
  if (!start_colour.empty()) require_size("start_colour", start_colour.size(), m);
  require_size("solution_Ns", solution_Ns.size(), m);
  require_size("solution_rate_mps", solution_rate_mps.size(), m);
  for (std::size_t c = 0; c < m; ++c) {
    const bool first_ok = first[c] >= 0 && std::size_t(first[c]) < n;
    const bool second_ok = second[c] >= -4 && std::size_t(second[c] + 4) < n + 4 && second[c] != first[c];
    if (!first_ok || !second_ok)
      throw std::invalid_argument("contact problem contact " + std::to_string(c) + ": members " +
                                  std::to_string(first[c]) + ", " + std::to_string(second[c]) + " are not two of the " +
                                  std::to_string(n) + " grains (or a grain and a wall code -4..-1)");
  }
  if (!(dt_s > 0.0)) throw std::invalid_argument("contact problem dt_s is not positive");
}

DelassusCsr delassus_csr(const ContactProblem& p) {
  const auto by_grain = contacts_by_grain(p);
  DelassusCsr d;
  d.row_offset.assign(1, 0);
  std::vector<std::pair<std::int32_t, double>> row;
  for (std::size_t c = 0; c < p.contact_count(); ++c) {
    row.clear();
    const std::int32_t members[2] = {p.first[c], p.second[c]};
    for (const std::int32_t g : members) {
      if (is_wall_member(g)) continue;
      const double sign_c = sign_on(p, c, g), inv_m = p.inv_mass_per_kg[std::size_t(g)];
      for (const std::int32_t other : by_grain[std::size_t(g)]) {
        const std::size_t o = std::size_t(other);
        const double dot = p.normal[2 * c] * p.normal[2 * o] + p.normal[2 * c + 1] * p.normal[2 * o + 1];
        row.emplace_back(other, sign_c * sign_on(p, o, g) * dot * inv_m);
      }
    }
    std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (k > 0 && row[k].first == row[k - 1].first)
        d.value.back() += row[k].second;  // the diagonal, once from each member
      else
        d.column.push_back(row[k].first), d.value.push_back(row[k].second);
    }
    d.row_offset.push_back(std::int64_t(d.column.size()));
  }
  return d;
}

std::vector<double> multiply(const DelassusCsr& d, const std::vector<double>& x) {
  std::vector<double> y(d.row_offset.size() - 1, 0.0);
  for (std::size_t r = 0; r < y.size(); ++r)
    for (std::int64_t k = d.row_offset[r]; k < d.row_offset[r + 1]; ++k)
      y[r] += d.value[std::size_t(k)] * x[std::size_t(d.column[std::size_t(k)])];
  return y;
}

double natural_residual_m(const ContactProblem& p, const std::vector<double>& impulse_Ns,
                          const std::vector<double>& rate_mps) {
  double largest = 0.0;
  for (std::size_t c = 0; c < p.contact_count(); ++c)
    largest = std::max(largest, std::abs(std::min(impulse_Ns[c] * p.inv_mass_sum_per_kg[c], rate_mps[c])));
  return largest * p.dt_s;
}

void write_contact_problem(const std::string& path, const ContactProblem& problem, bool create) {
  problem.validate();
  h5::File file(path, create ? h5::File::Mode::create_truncate : h5::File::Mode::read_write);
  if (create) {
    file.set_attribute("/", "format", std::string(problem_format_name));
    file.set_attribute<std::int32_t>("/", "contact_problem_format_version", contact_problem_format_version);
  } else {
    check_header(file);
  }
  if (file.exists(group_of(problem.step))) file.fail(group_of(problem.step), "this step is in the file already");
  write_problem(file, problem);
  file.close();
}

std::vector<std::int64_t> contact_problem_steps(const std::string& path) {
  const h5::File file(path, h5::File::Mode::read_only);
  check_header(file);
  std::vector<std::int64_t> steps;
  for (const std::string& name : file.member_names("/"))
    if (name.rfind("step_", 0) == 0) steps.push_back(file.attribute<std::int64_t>("/" + name, "step"));
  std::sort(steps.begin(), steps.end());
  return steps;
}

ContactProblem read_contact_problem(const std::string& path, std::int64_t step) {
  const h5::File file(path, h5::File::Mode::read_only);
  check_header(file);
  const std::string g = group_of(step);
  if (!file.exists(g)) file.fail(g, "no contact problem of step " + std::to_string(step) + " in the file");
  ContactProblem p = read_problem(file, g);
  try {
    p.validate();
  } catch (const std::invalid_argument& error) {
    file.fail(g, error.what());
  }
  return p;
}

}  // namespace grt
