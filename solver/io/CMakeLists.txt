# Files: HDF5 output with its XDMF sidecar, checkpoints, and what the build is. Host-only.
grt_add_layer(grt_io FOLDER solver/io HOST_ONLY
  SOURCES build_info.cpp cadence.cpp checkpoint.cpp contact_problem_file.cpp ensemble_summary_file.cpp file_io.cpp hdf5_io.cpp output_file.cpp snapshot_checks.cpp xdmf.cpp "${GRT_BUILD_INFO_CPP}"
  USES grt_kernel_types grt_scene grt_analysis
  PRIVATE_LIBS HDF5::HDF5)
add_dependencies(grt_io grt_git_revision)
add_library(grt::io ALIAS grt_io)
