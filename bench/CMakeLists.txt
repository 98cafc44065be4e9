find_package(benchmark REQUIRED)

# The Kokkos-initialising main with the triad reference; every benchmark binary links it.
add_library(grt_bench_main STATIC bench_main.cpp bandwidth.cpp bench_options.cpp)
target_link_libraries(grt_bench_main PUBLIC grt_model grt_app_host benchmark::benchmark)
target_include_directories(grt_bench_main PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")

function(grt_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE grt_bench_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
endfunction()

grt_add_benchmark(grt-bench-kernels bench_triad.cpp bench_reductions.cpp)
grt_add_benchmark(grt-bench-smoothing bench_smoothing.cpp)
grt_add_benchmark(grt-bench-contacts bench_cell_binning.cpp bench_contacts.cpp bench_contact_problems.cpp contact_problems.cpp
                  dense_packing.cpp)
grt_add_benchmark(grt-bench-pressure bench_pressure.cpp)
grt_add_benchmark(grt-bench-simulation bench_simulation.cpp launch_counter.cpp)
