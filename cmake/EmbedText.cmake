# Script mode: writes OUTPUT, a C++ file defining `const std::string_view SYMBOL` (qualified
# name, e.g. grt::embedded::default_scene_toml) that holds the text of INPUT verbatim, so that
# a file in the source tree and its compiled-in copy cannot drift apart.
file(READ "${INPUT}" text)
set(delimiter "grt_embedded")
string(FIND "${text}" ")${delimiter}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter )${delimiter}\"")
endif()
string(REGEX REPLACE "::[^:]*$" "" namespace "${SYMBOL}")
string(REGEX REPLACE "^.*::" "" name "${SYMBOL}")
set(content "// Generated from ${INPUT} by cmake/EmbedText.cmake; do not edit.
#include <string_view>
namespace ${namespace} {
extern const std::string_view ${name};
const std::string_view ${name} = R\"${delimiter}(${text})${delimiter}\";
}  // namespace ${namespace}
")
file(WRITE "${OUTPUT}" "${content}")
