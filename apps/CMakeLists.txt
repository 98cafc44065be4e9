find_package(CLI11 REQUIRED)
add_executable(grt-kokkos grt-kokkos/main.cpp)
target_link_libraries(grt-kokkos PRIVATE grt::solver CLI11::CLI11)
set_target_properties(grt-kokkos PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
