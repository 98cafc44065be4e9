# The gas pressure equation: its linear system, multigrid and the solvers built on it. The
# coarsest level's factorisation (Eigen) is a host-only library of its own.
grt_add_layer(grt_pressure_coarsest FOLDER solver/pressure HOST_ONLY
  SOURCES coarsest_level_solver.cpp
  PRIVATE_LIBS Eigen3::Eigen)
grt_add_layer(grt_pressure FOLDER solver/pressure
  SOURCES pressure_multigrid.cpp pressure_solver.cpp pressure_step.cpp pressure_system.cpp
  USES grt_kernels grt_pressure_coarsest)
add_library(grt::pressure ALIAS grt_pressure)
