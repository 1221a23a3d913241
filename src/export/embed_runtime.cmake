# Writes OUT: a C++ initializer list of {file name, file text} for each of FILES
# (names in DIR, ','-separated), as raw string literals. Run at build time by
# src/CMakeLists.txt, so calforge carries exactly the runtime sources of its
# own tree (export/c_runtime_files.hpp writes them beside a generated header).
set(_text "// Generated from src/runtime by src/export/embed_runtime.cmake: do not edit.\n")
string(REPLACE "," ";" FILES "${FILES}")
foreach(_f IN LISTS FILES)
  file(READ "${DIR}/${_f}" _content)
  string(FIND "${_content}" ")cf_runtime\"" _clash)
  if(NOT _clash EQUAL -1)
    message(FATAL_ERROR "${_f} contains the raw-string delimiter )cf_runtime\"")
  endif()
  string(APPEND _text "{\"${_f}\", R\"cf_runtime(${_content})cf_runtime\"},\n")
endforeach()
file(WRITE "${OUT}.tmp" "${_text}")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")
