#pragma once
// The contact problem of one step as a file (docs/output-format.md, "The contact problem file"):
// everything that defines the step's frictionless contact LCP
//     find λ ≥ 0 with r = Dλ + b ≥ 0 and λ·r = 0,   D = J M⁻¹ Jᵀ,   b = g⁺/Δt + J v*,
// its warm start and the solution the run found, so that any solver (ours in grt-bench-contacts
// --problem, or another library's) can be run on the same real steps of a run. D is written as
// CSR for tools that take a matrix; the grains and the contact geometry are there for those that
// work matrix-free (ours) or need positions (aggregation by place).

#include <cstdint>
#include <string>
#include <vector>

namespace grt {

/// Root attribute contact_problem_format_version; a reader refuses other versions.
inline constexpr int contact_problem_format_version = 1;

struct ContactProblem {
  std::int64_t step = 0;  ///< the step whose problem this is
  double time_s = 0.0;    ///< at the start of the step
  double dt_s = 0.0;
  double mean_diameter_m = 0.0;  ///< d̄: tolerances are in these
  double width_m = 0.0, height_m = 0.0;
  /// The settings of the solve (ProjectionSettings): the target gap, the stopping rule, the scheme.
  double overlap_recovery = 0.0, max_recovery_speed_mps = 0.0, overlap_slop_m = 0.0;
  double residual_tolerance_m = 0.0, impact_tolerance_m = 0.0;
  std::int32_t max_iterations = 0, impact_max_iterations = 0;
  std::string scheme;                                             ///< "apgd", "gauss_seidel" or "jacobi"
  double jacobi_relaxation = 0.0, gauss_seidel_relaxation = 0.0;  ///< ω of the sweeps

  /// Grains in the simulation's slot order (the indices of first/second); grain_number maps a
  /// slot to the grain's number in the output and checkpoints.
  std::vector<std::int32_t> grain_number;
  std::vector<double> position_m, free_velocity_mps;  ///< N·2
  std::vector<double> diameter_m, inv_mass_per_kg;    ///< N

  /// Contacts in the solver's order (increasing key). second < 0 is a wall: −4 left, −3 right,
  /// −2 bottom, −1 top. The normal points from the second member to the first.
  std::vector<std::int32_t> first, second;
  std::vector<double> normal;                      ///< m·2
  std::vector<double> gap_m, inv_mass_sum_per_kg;  ///< g_c, w_c = D_cc
  std::vector<double> target_gap_m;                ///< g⁺_c (overlap recovery and slop applied)
  std::vector<double> free_rate_mps;               ///< b_c = g⁺_c/Δt + n_c·(v*_i − v*_j)
  std::vector<double> warm_start_Ns;               ///< λ the solve started from
  /// The Gauss–Seidel colouring the solve started from (the last step's colours carried over,
  /// −1 for a new contact); empty for the schemes without colours, or none carried over.
  std::vector<std::int32_t> start_colour;
  std::vector<double> solution_Ns;        ///< λ the solve returned
  std::vector<double> solution_rate_mps;  ///< r = Dλ + b at the solution

  /// The run's solve: iterations, natural residual Δt‖min(λw, r)‖∞ and largest gap violation.
  std::int32_t iterations = 0;
  double residual_m = 0.0, max_gap_violation_m = 0.0;

  std::size_t grain_count() const { return diameter_m.size(); }
  std::size_t contact_count() const { return first.size(); }
  /// Throws std::invalid_argument naming the first array whose size does not fit the others,
  /// or a contact whose members are not grains (or a wall) of the problem.
  void validate() const;
};

/// D = J M⁻¹ Jᵀ in compressed sparse rows: row c holds D_cc = w_c and, for every contact c'
/// sharing a grain g with c, D_cc' = s_cg s_c'g n_c·n_c' / m_g (s = +1 where g is the first
/// member, −1 where it is the second); columns increasing.
struct DelassusCsr {
  std::vector<std::int64_t> row_offset;  ///< m + 1
  std::vector<std::int32_t> column;
  std::vector<double> value;
};
DelassusCsr delassus_csr(const ContactProblem& problem);

/// y = D x.
std::vector<double> multiply(const DelassusCsr& d, const std::vector<double>& x);

/// Δt·max_c |min(λ_c w_c, r_c)| (m), the natural residual the solvers stop on.
double natural_residual_m(const ContactProblem& problem, const std::vector<double>& impulse_Ns,
                          const std::vector<double>& rate_mps);

/// Adds `problem` to the contact problem file `path` as the group /step_<step>, creating the file
/// if `create` (replacing one that exists: the run checked the path before it started).
/// Throws FileError.
void write_contact_problem(const std::string& path, const ContactProblem& problem, bool create);

/// The steps a contact problem file holds, in increasing order. Throws FileError.
std::vector<std::int64_t> contact_problem_steps(const std::string& path);

/// Reads the problem of `step` back (validated). Throws FileError if the file is not a contact
/// problem file of this version, has no such step, or its arrays do not fit together.
ContactProblem read_contact_problem(const std::string& path, std::int64_t step);

}  // namespace grt
