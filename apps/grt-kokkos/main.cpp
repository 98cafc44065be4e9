// grt-kokkos: the command-line program. Kokkos' own options (--kokkos-...) pass through to
// Kokkos; everything else is parsed here.

#include <Kokkos_Core.hpp>

#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/grt-kokkos/smoke_run.hpp"
#include "solver/build_info.hpp"
#include "solver/runtime.hpp"

namespace {

std::string version_line() {
  return std::string("grt-kokkos ") + grt::build::version + " (" + grt::build::git_revision + ")";
}

}  // namespace

int main(int argc, char* argv[]) {
  grt::ensure_openmp_thread_binding(argc, argv);
  auto args = grt::split_kokkos_arguments(argc, argv);
  grt::Argv kokkos_argv(args.kokkos), program_argv(args.program);
  Kokkos::ScopeGuard kokkos(kokkos_argv.argc(), kokkos_argv.argv());

  CLI::App app{"grt-kokkos: granular Rayleigh-Taylor instability simulator on Kokkos"};
  app.set_version_flag("--version", version_line());
  app.require_subcommand(1);
  app.footer(
      "Kokkos options (--kokkos-...) are passed to Kokkos. Threads: set OMP_NUM_THREADS.\n"
      "Run 'grt-kokkos <subcommand> --help' for a subcommand's options.");

  auto* info = app.add_subcommand("info", "Print version, git revision, Kokkos, backends, threads, precision");
  auto* run = app.add_subcommand("run", "Run a simulation (for now: a kernel smoke run on the default space)");

  CLI11_PARSE(app, program_argv.argc(), program_argv.argv());

  if (*info) std::cout << grt::build::format_info(grt::build::collect_info());
  if (*run) return grt::app::smoke_run(std::cout);
  return 0;
}
