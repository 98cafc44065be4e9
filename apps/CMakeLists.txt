# The command-line program. Its host-only part (command line, analyze, progress, signals,
# start-up) never goes through nvcc; the device part (run, info, Kokkos itself) links the model
# privately, so that its Kokkos usage does not reach main.cpp.
find_package(CLI11 REQUIRED)
grt_add_layer(grt_app_host FOLDER apps/grt-kokkos HOST_ONLY
  SOURCES grt-kokkos/analyze_command.cpp grt-kokkos/interrupt.cpp grt-kokkos/progress.cpp grt-kokkos/runtime.cpp
  USES grt_scene grt_analysis grt_io)
grt_add_layer(grt_app_device FOLDER apps/grt-kokkos
  SOURCES grt-kokkos/device_session.cpp grt-kokkos/run_command.cpp
  USES grt_app_host
  PRIVATE_USES grt_model)
add_executable(grt-kokkos grt-kokkos/main.cpp)
target_link_libraries(grt-kokkos PRIVATE grt_app_host grt_app_device CLI11::CLI11)
set_target_properties(grt-kokkos PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
