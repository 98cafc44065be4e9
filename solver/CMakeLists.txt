# Physics and orchestration built from the kernels; host-only libraries live here.
add_library(grt_solver STATIC
  build_info.cpp
  runtime.cpp
  "${GRT_BUILD_INFO_CPP}")
add_library(grt::solver ALIAS grt_solver)
add_dependencies(grt_solver grt_git_revision)
target_link_libraries(grt_solver PUBLIC grt::kernels)
