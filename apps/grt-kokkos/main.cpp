// grt-kokkos: the command-line program. Kokkos' own options (--kokkos-...) pass through to
// Kokkos; everything else is parsed here. Host-only: Kokkos is started by the device module,
// and only for the commands that need it (run, info; device_module.hpp).

#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/grt-kokkos/analyze_command.hpp"
#include "apps/grt-kokkos/device_module.hpp"
#include "apps/grt-kokkos/ensemble_command.hpp"
#include "apps/grt-kokkos/process_group.hpp"
#include "apps/grt-kokkos/run_command.hpp"
#include "apps/grt-kokkos/runtime.hpp"
#include "solver/io/build_info.hpp"

namespace {

std::string version_line() {
  return std::string("grt-kokkos ") + grt::build::version + " (" + grt::build::git_revision + ")";
}

void add_run_options(CLI::App& run, grt::RunOptions& o) {
  run.add_option("scene", o.scene_path, "Scene file (TOML, docs/scenes.md); without one the built-in scene runs")
      ->check(CLI::ExistingFile);
  run.add_option("-o,--output", o.output_path, "Output HDF5 file (default: <scene name>.h5, default.h5 built-in)");
  run.add_option("--set", o.overrides, "Override a scene key, e.g. --set time.end_s=0.05 (repeatable)")
      ->type_name("KEY=VALUE");
  run.add_option("--restart", o.restart_path, "Continue from this checkpoint (.ckpt)")->check(CLI::ExistingFile);
  run.add_option("--packing", o.packing_path, "Start from this saved packing instead of settling one")
      ->check(CLI::ExistingFile);
  run.add_option("--save-packing", o.save_packing_path, "Save the settled packing to this file");
  run.add_option("--contact-problems", o.contact_problem_steps,
                 "Write the contact problem of these steps (e.g. 1200,1500) to <output>-contact-problems.h5")
      ->delimiter(',')
      ->check(CLI::PositiveNumber)
      ->type_name("STEP,...");
  run.add_flag("--force", o.force, "Overwrite existing output, checkpoint and packing files");
  run.get_option("--restart")->excludes(run.get_option("scene"))->excludes(run.get_option("--packing"));
}

/// --member is only set in `o` when given.
CLI::Option* add_ensemble_options(CLI::App& ensemble, grt::EnsembleOptions& o, std::size_t& member) {
  ensemble.add_option("scenes", o.scene_paths, "Scene files (TOML); without one the built-in scene")
      ->check(CLI::ExistingFile);
  ensemble.add_option("--seeds", o.seeds, "Seeds, e.g. 1,2,3: one member per scene and seed (grains.seed)")
      ->required()
      ->delimiter(',');
  ensemble.add_option("--set", o.overrides, "Override a scene key of every member (repeatable)")
      ->type_name("KEY=VALUE");
  ensemble.add_option("-o,--output-dir", o.directory, "Directory of the members' files and the summary")->required();
  auto* member_option = ensemble.add_option("--member", member,
                                            "Run only member I (0-based, scene-major), e.g. $SLURM_ARRAY_TASK_ID; "
                                            "writes no summary");
  ensemble.add_flag("--summary-only", o.summary_only, "Run nothing; write the summary of what the directory holds")
      ->excludes(member_option);
  return member_option;
}

/// --threshold is only set in `o` when given, so the scene's threshold applies otherwise.
CLI::Option* add_analyze_options(CLI::App& analyze, grt::AnalyzeOptions& o, double& threshold) {
  analyze.add_option("output", o.output_path, "Output file of a run (HDF5); /analysis in it is replaced")
      ->required()
      ->check(CLI::ExistingFile);
  analyze.add_option("--csv", o.csv_path,
                     "CSV of <k>, sigma_k and the interface peak per frame (default: the output's name with .csv); "
                     "the interface spectra go to <its name>-interface-spectra.csv beside it");
  return analyze.add_option("--threshold", threshold,
                            "Solid fraction in (0, 1) that marks the interface (default: the scene's "
                            "analysis.interface_threshold)");
}

}  // namespace

int main(int argc, char* argv[]) {
  grt::ensure_openmp_thread_binding(argc, argv);
  auto args = grt::split_kokkos_arguments(argc, argv);
  grt::Argv program_argv(args.program);

  CLI::App app{"grt-kokkos: granular Rayleigh-Taylor instability simulator on Kokkos"};
  app.set_version_flag("--version", version_line());
  app.require_subcommand(1);
  app.footer(
      "Kokkos options (--kokkos-...) are passed to Kokkos. Threads: set OMP_NUM_THREADS.\n"
      "Run 'grt-kokkos <subcommand> --help' for a subcommand's options.");

  auto* info = app.add_subcommand("info", "Print version, git revision, Kokkos, backends, threads, precision");
  grt::RunOptions run_options;
  auto* run = app.add_subcommand("run", "Run a simulation: settle the packing, turn the cell over, write the output");
  add_run_options(*run, run_options);
  grt::EnsembleOptions ensemble_options;
  std::size_t member = 0;
  auto* ensemble =
      app.add_subcommand("ensemble", std::string("Run scene files x seeds into a directory and summarise them; ") +
                                         grt::ProcessGroup::build_description());
  const CLI::Option* member_option = add_ensemble_options(*ensemble, ensemble_options, member);
  grt::AnalyzeOptions analyze_options;
  double threshold = 0.0;
  auto* analyze = app.add_subcommand(
      "analyze", "Analyse every frame of an output file: write /analysis into it and the CSV files beside it");
  const CLI::Option* threshold_option = add_analyze_options(*analyze, analyze_options, threshold);

  try {
    app.parse(program_argv.argc(), program_argv.argv());
  } catch (const CLI::ParseError& error) {
    // --help and --version end the parse with status 0; every usage error is status 2, as
    // the README promises (CLI11's own codes, e.g. 108 for an excluded option, are not).
    return app.exit(error) == 0 ? 0 : grt::run_bad_input;
  }

  if (*info) std::cout << grt::build::format_info(grt::device_info(args.kokkos));
  if (*run) return grt::run_on_device(args.kokkos, run_options);
  if (*ensemble) {
    if (member_option->count() > 0) ensemble_options.member = member;
    return grt::ensemble_command(args.kokkos, ensemble_options);
  }
  if (*analyze) {
    if (threshold_option->count() > 0) analyze_options.interface_threshold = threshold;
    return grt::analyze_command(analyze_options);
  }
  return 0;
}
