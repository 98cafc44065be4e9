# Physics and orchestration built from the kernels; host-only libraries live here.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(FFTW3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)

add_library(grt_solver STATIC
  analysis_field.cpp
  build_info.cpp
  frame_analysis.cpp
  grain_placement.cpp
  interface.cpp
  interrupt.cpp
  phase_timer.cpp
  progress.cpp
  runtime.cpp
  spectrum.cpp
  "${GRT_BUILD_INFO_CPP}")
add_library(grt::solver ALIAS grt_solver)
add_dependencies(grt_solver grt_git_revision)
target_link_libraries(grt_solver
  PUBLIC grt::kernels Eigen3::Eigen FFTW3::fftw3 HDF5::HDF5 tomlplusplus::tomlplusplus)
