# The scene: what a run simulates, its validation, and its TOML form. Host-only.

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

if(GRT_BUILD_FUZZERS)
  # The fuzz targets compile toml++ into this layer from its headers (it ships the whole library
  # there), so that the fuzzers see its branches and the sanitizers check it; Debian's shared
  # libtomlplusplus is neither instrumented nor checked.
  get_target_property(grt_toml_include tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
  set(grt_toml_lib "")
else()
  set(grt_toml_lib tomlplusplus::tomlplusplus)
endif()
grt_add_layer(grt_scene FOLDER solver/scene HOST_ONLY
  SOURCES scene.cpp scene_parse.cpp toml_unreadable_character.cpp "${GRT_DEFAULT_SCENE_CPP}"
  USES grt_kernel_types
  PRIVATE_LIBS ${grt_toml_lib})
if(GRT_BUILD_FUZZERS)
  target_include_directories(grt_scene SYSTEM PRIVATE ${grt_toml_include})
  target_compile_definitions(grt_scene PRIVATE TOML_HEADER_ONLY=1)
endif()
add_library(grt::scene ALIAS grt_scene)
