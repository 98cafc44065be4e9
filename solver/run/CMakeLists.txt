# The run's life cycle (docs/architecture.md, "One run"): the packing a run starts from, its
# flow with frames, inline analyses and checkpoints, and what it reports, for the command line
# and any C++ caller. What a run is asked and what it reports (run_options.hpp, run_report.hpp)
# is plain C++, a host-only layer of its own, so that the command line's host-only front end
# fills it in; the run itself is a Kokkos layer.
grt_add_layer(grt_run_interface FOLDER solver/run HOST_ONLY INTERFACE
  USES grt_kernel_types grt_scene)
grt_add_layer(grt_run FOLDER solver/run
  SOURCES run_packing.cpp scene_run.cpp
  USES grt_run_interface grt_model grt_io grt_analysis grt_scene)
add_library(grt::run ALIAS grt_run)
