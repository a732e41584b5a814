# Embeds text files in a C++ header as raw string literals (cmake -P script).
#   cmake -DOUTPUT=<header> -DINPUTS="<file>;<file>..." -DNAMESPACE=<ns> -P EmbedText.cmake
# Each file becomes `inline constexpr std::string_view k<Name>`, the name the CamelCase of its
# directory and file name: view/page.html -> kViewPageHtml.

# Above this size -Wpedantic warns (-Woverlength-strings: ISO C++ requires 65536 characters).
set(max_bytes 65000)
set(delimiter "fc_embed")

set(text "// Generated from the files below by cmake/EmbedText.cmake at build time: do not edit.\n")
string(APPEND text "#pragma once\n\n#include <string_view>\n\nnamespace ${NAMESPACE} {\n")
foreach(input IN LISTS INPUTS)
  get_filename_component(directory "${input}" DIRECTORY)
  get_filename_component(directory "${directory}" NAME)
  get_filename_component(file_name "${input}" NAME)
  string(REGEX REPLACE "[^A-Za-z0-9]+" ";" parts "${directory}_${file_name}")
  set(name "k")
  foreach(part IN LISTS parts)
    string(SUBSTRING "${part}" 0 1 first)
    string(SUBSTRING "${part}" 1 -1 rest)
    string(TOUPPER "${first}" first)
    string(APPEND name "${first}${rest}")
  endforeach()
  file(READ "${input}" content)
  string(LENGTH "${content}" bytes)
  if(bytes GREATER max_bytes)
    message(FATAL_ERROR "${input}: ${bytes} bytes, more than ${max_bytes}: split the file")
  endif()
  string(FIND "${content}" ")${delimiter}\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${input}: contains the raw string delimiter )${delimiter}\"")
  endif()
  string(APPEND text "\n// ${directory}/${file_name}\n")
  string(APPEND text "inline constexpr std::string_view ${name} = R\"${delimiter}(${content})${delimiter}\";\n")
endforeach()
string(APPEND text "\n}  // namespace ${NAMESPACE}\n")
file(WRITE "${OUTPUT}.tmp" "${text}")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
