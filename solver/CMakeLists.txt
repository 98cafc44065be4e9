# Physics and orchestration built from the kernels; host-only libraries live here.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(FFTW3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)

# The built-in scene is scenes/default.toml, compiled in: one source for the file and the program.
set(GRT_DEFAULT_SCENE_TOML "${PROJECT_SOURCE_DIR}/scenes/default.toml")
set(GRT_DEFAULT_SCENE_CPP "${CMAKE_BINARY_DIR}/generated/default_scene_toml.cpp")
add_custom_command(
  OUTPUT "${GRT_DEFAULT_SCENE_CPP}"
  COMMAND "${CMAKE_COMMAND}"
    -DINPUT=${GRT_DEFAULT_SCENE_TOML}
    -DOUTPUT=${GRT_DEFAULT_SCENE_CPP}
    -DSYMBOL=grt::embedded::default_scene_toml
    -P "${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake"
  DEPENDS "${GRT_DEFAULT_SCENE_TOML}" "${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake"
  COMMENT "Embedding scenes/default.toml"
  VERBATIM)

add_library(grt_solver STATIC
  analysis_field.cpp
  analyze.cpp
  build_info.cpp
  checkpoint.cpp
  contact_stage.cpp
  file_io.cpp
  frame_analysis.cpp
  frame_sampler.cpp
  gas_stage.cpp
  grain_placement.cpp
  hdf5_io.cpp
  initial_packing.cpp
  interface.cpp
  interrupt.cpp
  output_file.cpp
  phase_timer.cpp
  pressure_multigrid.cpp
  pressure_solver.cpp
  pressure_step.cpp
  pressure_system.cpp
  progress.cpp
  run.cpp
  runtime.cpp
  scene.cpp
  scene_parse.cpp
  simulation.cpp
  simulation_checkpoint.cpp
  spectrum.cpp
  time_step_control.cpp
  xdmf.cpp
  "${GRT_BUILD_INFO_CPP}"
  "${GRT_DEFAULT_SCENE_CPP}")
add_library(grt::solver ALIAS grt_solver)
add_dependencies(grt_solver grt_git_revision)
target_link_libraries(grt_solver
  PUBLIC grt::kernels Eigen3::Eigen FFTW3::fftw3 HDF5::HDF5 tomlplusplus::tomlplusplus)
