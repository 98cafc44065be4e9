# The layers of the code (docs/architecture.md): one library per folder, with the layers it may
# use declared once here and enforced twice: by linking (a layer sees the headers and symbols of
# the layers it uses, and nothing else), and by grt_layer_check, a build step that fails when a
# file includes a header of a folder its layer may not use.
#
#   grt_add_layer(<target> FOLDER <dir> [HOST_ONLY] [INTERFACE] SOURCES ... USES <layer targets>
#                 [PRIVATE_USES <layer targets>] [PRIVATE_LIBS ...] [PUBLIC_LIBS ...])
#
# PRIVATE_USES are layers linked privately: their headers may be included in the sources, but
# their usage requirements (Kokkos, say) do not reach the targets that link this one.
#
# HOST_ONLY layers compile with the host compiler: they must not use Kokkos, directly or through
# a layer they use, so that nvcc never sees TOML, HDF5, FFTW or Eigen (shared KOKKOS.md).

set(GRT_LAYER_CHECK_STAMP "${CMAKE_BINARY_DIR}/generated/layer_check.stamp")
set_property(GLOBAL PROPERTY GRT_LAYERS "")

function(grt_add_layer target)
  cmake_parse_arguments(L "HOST_ONLY;INTERFACE" "FOLDER" "SOURCES;USES;PRIVATE_USES;PRIVATE_LIBS;PUBLIC_LIBS" ${ARGN})
  if(L_INTERFACE)
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  else()
    add_library(${target} STATIC ${L_SOURCES})
    # Position-independent: the layers are also linked into the device module (apps/).
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    set(scope PUBLIC)
    target_link_libraries(${target} PRIVATE ${L_PRIVATE_USES} ${L_PRIVATE_LIBS})
    add_dependencies(${target} grt_layer_check)
  endif()
  target_link_libraries(${target} ${scope} grt::options ${L_USES} ${L_PUBLIC_LIBS})
  foreach(used IN LISTS L_USES L_PRIVATE_USES)
    get_target_property(used_host_only ${used} GRT_LAYER_HOST_ONLY)
    if(L_HOST_ONLY AND NOT used_host_only)
      message(FATAL_ERROR "layer ${target} is host-only but uses ${used}, which compiles Kokkos code")
    endif()
  endforeach()
  set(all_uses ${L_USES} ${L_PRIVATE_USES})
  set_target_properties(${target} PROPERTIES GRT_LAYER_FOLDER "${L_FOLDER}" GRT_LAYER_HOST_ONLY "${L_HOST_ONLY}"
                                             GRT_LAYER_USES "${all_uses}")
  set_property(GLOBAL APPEND PROPERTY GRT_LAYERS ${target})
endfunction()

# The folders a layer's files may include from: its own and those of every layer it uses,
# transitively.
function(grt_layer_allowed_folders target out)
  get_target_property(folder ${target} GRT_LAYER_FOLDER)
  set(folders "${folder}")
  get_target_property(uses ${target} GRT_LAYER_USES)
  foreach(used IN LISTS uses)
    grt_layer_allowed_folders(${used} used_folders)
    list(APPEND folders ${used_folders})
  endforeach()
  list(REMOVE_DUPLICATES folders)
  set(${out} "${folders}" PARENT_SCOPE)
endfunction()

# Call once, after every layer is declared: writes the rules (one line per folder: the folder,
# then the folders it may include from) and the build step that checks every file against them.
function(grt_finish_layers)
  get_property(layers GLOBAL PROPERTY GRT_LAYERS)
  set(rules "")
  set(files "")
  foreach(layer IN LISTS layers)
    get_target_property(folder ${layer} GRT_LAYER_FOLDER)
    grt_layer_allowed_folders(${layer} allowed)
    list(JOIN allowed " " allowed_text)
    string(APPEND rules "${folder} ${allowed_text}\n")
    file(GLOB folder_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/${folder}/*.hpp"
         "${PROJECT_SOURCE_DIR}/${folder}/*.cpp")
    list(APPEND files ${folder_files})
  endforeach()
  list(REMOVE_DUPLICATES files)
  set(rules_file "${CMAKE_BINARY_DIR}/generated/layer_rules.txt")
  file(WRITE "${rules_file}" "${rules}")
  add_custom_command(
    OUTPUT "${GRT_LAYER_CHECK_STAMP}"
    COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DRULES=${rules_file}
            -DSTAMP=${GRT_LAYER_CHECK_STAMP} -P "${PROJECT_SOURCE_DIR}/cmake/CheckLayerIncludes.cmake"
    DEPENDS ${files} "${rules_file}" "${PROJECT_SOURCE_DIR}/cmake/CheckLayerIncludes.cmake"
    COMMENT "Checking that every file includes only the layers it may use"
    VERBATIM)
  add_custom_target(grt_layer_check_run DEPENDS "${GRT_LAYER_CHECK_STAMP}")
  add_dependencies(grt_layer_check grt_layer_check_run)
endfunction()

add_custom_target(grt_layer_check)
