# talus_enum_names(<target> <file.idl>...)
# One name table per contract enum, generated from idl/ at configure time (re-run when an IDL
# file changes), so no process writes its own switch over an enum:
#   const char* enum_name(msg::E v)          the enumerator as in the IDL ("SAFETY_STATE_ARMED")
#   const char* short_name(msg::E v)         without the prefix all enumerators share ("ARMED")
#   const char* lower_name(msg::E v)         short_name in lower case ("armed", "bridge")
#   bool parse_short_name(const std::string&, msg::E&)   the inverse of short_name, any case
# An unknown value (a newer peer's enumerator) is "?".
function(talus_enum_names target)
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/enum_names)
  set(decls "")
  set(defs "")
  set(includes "")
  foreach(idl ${ARGN})
    set(path ${CMAKE_CURRENT_SOURCE_DIR}/${idl})
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path})
    get_filename_component(stem ${idl} NAME_WE)
    file(READ ${path} text)
    string(REGEX REPLACE "//[^\n]*" "" text "${text}")
    string(REGEX MATCHALL "enum[ \t\r\n]+[A-Za-z_][A-Za-z0-9_]*[ \t\r\n]*{[^}]*}" enums "${text}")
    if(enums)
      string(APPEND includes "#include \"talus/msg/${stem}.hpp\"\n")
    endif()
    foreach(e ${enums})
      string(REGEX REPLACE "enum[ \t\r\n]+([A-Za-z_][A-Za-z0-9_]*).*" "\\1" name "${e}")
      string(REGEX REPLACE ".*{([^}]*)}.*" "\\1" body "${e}")
      string(REGEX REPLACE "[ \t\r\n]" "" body "${body}")
      string(REPLACE "," ";" values "${body}")
      list(FILTER values EXCLUDE REGEX "^$")
      # The prefix every enumerator shares, cut at an underscore.
      list(GET values 0 prefix)
      foreach(v ${values})
        while(NOT prefix STREQUAL "")
          string(LENGTH "${prefix}" n)
          string(SUBSTRING "${v}" 0 ${n} head)
          if(head STREQUAL prefix)
            break()
          endif()
          math(EXPR n "${n} - 1")
          string(SUBSTRING "${prefix}" 0 ${n} prefix)
        endwhile()
      endforeach()
      string(REGEX MATCH "^.*_" prefix "${prefix}")
      string(LENGTH "${prefix}" cut)
      set(cases "")
      set(short_cases "")
      set(lower_cases "")
      set(parse "")
      foreach(v ${values})
        string(SUBSTRING "${v}" ${cut} -1 s)
        string(APPEND cases "    case msg::${v}: return \"${v}\";\n")
        string(APPEND short_cases "    case msg::${v}: return \"${s}\";\n")
        string(TOLOWER "${s}" l)
        string(APPEND lower_cases "    case msg::${v}: return \"${l}\";\n")
        string(APPEND parse "  if (same_ci(s, \"${s}\")) { out = msg::${v}; return true; }\n")
      endforeach()
      string(APPEND decls "const char* enum_name(msg::${name} v);\nconst char* short_name(msg::${name} v);\nconst char* lower_name(msg::${name} v);\nbool parse_short_name(const std::string& s, msg::${name}& out);\n")
      string(APPEND defs "const char* enum_name(msg::${name} v) {\n  switch (v) {\n${cases}  }\n  return \"?\";\n}\n"
                         "const char* short_name(msg::${name} v) {\n  switch (v) {\n${short_cases}  }\n  return \"?\";\n}\n"
                         "const char* lower_name(msg::${name} v) {\n  switch (v) {\n${lower_cases}  }\n  return \"?\";\n}\n"
                         "bool parse_short_name(const std::string& s, msg::${name}& out) {\n${parse}  return false;\n}\n")
    endforeach()
  endforeach()
  file(MAKE_DIRECTORY ${out_dir}/talus)
  file(CONFIGURE OUTPUT ${out_dir}/talus/enum_names.hpp CONTENT
"#pragma once
// Generated from idl/ by cmake/TalusEnumNames.cmake: do not edit.
#include <string>

${includes}
namespace talus {

${decls}
}  // namespace talus
" @ONLY)
  file(CONFIGURE OUTPUT ${out_dir}/enum_names.cpp CONTENT
"// Generated from idl/ by cmake/TalusEnumNames.cmake: do not edit.
#include \"talus/enum_names.hpp\"

#include <cctype>

namespace talus {
namespace {
bool same_ci(const std::string& a, const char* b) {
  std::size_t i = 0;
  for (; i < a.size() && b[i] != '\\0'; ++i) {
    if (std::toupper(static_cast<unsigned char>(a[i])) != static_cast<unsigned char>(b[i])) return false;
  }
  return i == a.size() && b[i] == '\\0';
}
}  // namespace

${defs}
}  // namespace talus
" @ONLY)
  add_library(${target} STATIC ${out_dir}/enum_names.cpp)
  target_include_directories(${target} PUBLIC ${out_dir})
  target_link_libraries(${target} PUBLIC talus_contracts)  # the plain C++ types: no DDS
endfunction()
