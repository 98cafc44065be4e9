// A step's contact problem as a file (solver/io/contact_problem_file, solver/model/contact_problem):
// captured from a run, written and read back, its Delassus matrix is J M⁻¹ Jᵀ and its rates are
// Dλ + b, and put back on a device it is the same problem: solved with the run's settings from
// its warm start, it gives the run's iterations and impulses bit for bit.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "backends.hpp"
#include "kernels/contact_solver.hpp"
#include "small_scenes.hpp"
#include "solver/io/file_io.hpp"
#include "solver/model/contact_problem.hpp"
#include "solver/model/host_copy.hpp"
#include "solver/model/initial_packing.hpp"
#include "solver/model/simulation.hpp"
#include "temporary_directory.hpp"

namespace {

using Space = grt::test::SerialSpace;
using grt::test::small_scene;

/// Step 400 of the small scene's dry flow: the packing has landed on the floor (t ≈ 0.04 s), so
/// its contacts carry weight.
constexpr long landed_step = 400;

/// The problem of step `step` of the small scene's dry flow, with the scheme of `scheme_override`.
grt::ContactProblem captured_problem(long step, const std::string& scheme_override) {
  const grt::Scene scene = small_scene({scheme_override, "gas.enabled=false", "time.end_s=0.1"});
  static const grt::PackingResult packing = grt::make_packing<Space>(small_scene());
  grt::Simulation<Space> sim(scene, grt::SimulationPhysics::of(scene), packing.grains);
  sim.capture_contact_problems({step});
  while (sim.step() < step) {
    sim.advance();
    EXPECT_EQ(sim.contact_problem().has_value(), sim.step() == step);
  }
  return *sim.contact_problem();
}

struct Resolved {
  grt::ProjectionReport report;
  std::vector<double> impulse_Ns;
};

template <class ExecSpace>
Resolved solve_again(const grt::ContactProblem& problem) {
  using Mem = typename ExecSpace::memory_space;
  const auto d = grt::to_device<ExecSpace>(problem);
  grt::ImpulseView<Mem> impulse;
  typename grt::Grains<Mem>::Vector velocity;
  grt::ContactSolverWorkspace<Mem> workspace;
  Resolved r;
  r.report = grt::solve_from_warm_start<ExecSpace>(d, d.settings, impulse, velocity, workspace);
  r.impulse_Ns = grt::to_host_rows<double>(impulse);
  r.impulse_Ns.resize(problem.contact_count());
  return r;
}

}  // namespace

TEST(ContactProblem, ReadBackIsWhatWasWritten) {
  const grt::ContactProblem p = captured_problem(landed_step, "contacts.scheme=apgd");
  grt::test::TemporaryDirectory dir;
  const std::string path = dir.file("problems.h5");
  grt::ContactProblem other = p;
  other.step = landed_step + 1;
  grt::write_contact_problem(path, p, true);
  grt::write_contact_problem(path, other, false);
  EXPECT_EQ(grt::contact_problem_steps(path), (std::vector<std::int64_t>{landed_step, landed_step + 1}));
  const grt::ContactProblem q = grt::read_contact_problem(path, landed_step);
  EXPECT_EQ(q.first, p.first);
  EXPECT_EQ(q.second, p.second);
  EXPECT_EQ(q.normal, p.normal);
  EXPECT_EQ(q.free_velocity_mps, p.free_velocity_mps);
  EXPECT_EQ(q.warm_start_Ns, p.warm_start_Ns);
  EXPECT_EQ(q.solution_Ns, p.solution_Ns);
  EXPECT_EQ(q.grain_number, p.grain_number);
  EXPECT_EQ(q.iterations, p.iterations);
  EXPECT_EQ(q.scheme, "apgd");
  EXPECT_THROW(grt::read_contact_problem(path, landed_step + 2), grt::FileError);
  EXPECT_THROW(grt::write_contact_problem(path, p, false), grt::FileError) << "the step is there already";
}

TEST(ContactProblem, TheDelassusMatrixIsJMinvJtAndTheRatesAreDLambdaPlusB) {
  const grt::ContactProblem p = captured_problem(landed_step, "contacts.scheme=apgd");
  ASSERT_GT(p.contact_count(), 300u);
  const grt::DelassusCsr d = grt::delassus_csr(p);
  // D λ computed from the matrix against J M⁻¹ Jᵀ λ computed through the grains.
  std::vector<double> momentum(2 * p.grain_count(), 0.0);
  for (std::size_t c = 0; c < p.contact_count(); ++c) {
    const auto i = std::size_t(p.first[c]);
    momentum[2 * i] += p.solution_Ns[c] * p.normal[2 * c];
    momentum[2 * i + 1] += p.solution_Ns[c] * p.normal[2 * c + 1];
    if (p.second[c] >= 0) {
      const auto j = std::size_t(p.second[c]);
      momentum[2 * j] -= p.solution_Ns[c] * p.normal[2 * c];
      momentum[2 * j + 1] -= p.solution_Ns[c] * p.normal[2 * c + 1];
    }
  }
  const std::vector<double> product = grt::multiply(d, p.solution_Ns);
  double largest_rate = 0.0, largest_difference = 0.0, largest_rate_difference = 0.0;
  for (std::size_t c = 0; c < p.contact_count(); ++c) {
    const auto i = std::size_t(p.first[c]);
    double u = p.inv_mass_per_kg[i] * (p.normal[2 * c] * momentum[2 * i] + p.normal[2 * c + 1] * momentum[2 * i + 1]);
    if (p.second[c] >= 0) {
      const auto j = std::size_t(p.second[c]);
      u -= p.inv_mass_per_kg[j] * (p.normal[2 * c] * momentum[2 * j] + p.normal[2 * c + 1] * momentum[2 * j + 1]);
    }
    largest_rate = std::max({largest_rate, std::abs(u), std::abs(p.free_rate_mps[c])});
    largest_difference = std::max(largest_difference, std::abs(u - product[c]));
    // r = Dλ + b, the rates the run's velocities give.
    largest_rate_difference =
        std::max(largest_rate_difference, std::abs(product[c] + p.free_rate_mps[c] - p.solution_rate_mps[c]));
  }
  ASSERT_GT(largest_rate, 0.0);
  // Sums of a dozen terms in two orders: a few units in the last place of the largest rate.
  EXPECT_LT(largest_difference, 1e-12 * largest_rate);
  EXPECT_LT(largest_rate_difference, 1e-12 * largest_rate);
  // The diagonal is w_c (summed here from the grains' inverse masses: round-off apart).
  for (std::size_t c = 0; c < p.contact_count(); ++c)
    for (auto k = d.row_offset[c]; k < d.row_offset[c + 1]; ++k) {
      if (std::size_t(d.column[std::size_t(k)]) != c) continue;
      EXPECT_NEAR(d.value[std::size_t(k)], p.inv_mass_sum_per_kg[c], 1e-14 * p.inv_mass_sum_per_kg[c]);
    }
  // The natural residual of the stored solution is the one the run reported.
  EXPECT_DOUBLE_EQ(grt::natural_residual_m(p, p.solution_Ns, p.solution_rate_mps), p.residual_m);
}

TEST(ContactProblem, OnADeviceItIsTheSameProblemAsInTheRun) {
  for (const std::string scheme : {"contacts.scheme=apgd", "contacts.scheme=gauss_seidel"}) {
    const grt::ContactProblem p = captured_problem(landed_step, scheme);
    grt::test::on_each_backend([&](auto space) {
      using ExecSpace = decltype(space);
      const Resolved r = solve_again<ExecSpace>(p);
      EXPECT_EQ(r.report.iterations, p.iterations) << scheme;
      EXPECT_EQ(r.report.residual_m, p.residual_m) << scheme;
      EXPECT_EQ(r.impulse_Ns, p.solution_Ns) << scheme;
    });
  }
}

TEST(ContactProblem, AProblemWhoseContactsAreNotGrainsOfItIsRefused) {
  grt::ContactProblem p = captured_problem(landed_step, "contacts.scheme=apgd");
  p.second[3] = int(p.grain_count());
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.second[3] = -5;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  grt::test::TemporaryDirectory dir;
  EXPECT_THROW(grt::write_contact_problem(dir.file("bad.h5"), p, true), std::invalid_argument);
}
