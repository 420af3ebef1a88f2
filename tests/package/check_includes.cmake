# cmake -DINCLUDE_DIR=<include/> -P check_includes.cmake
# Fails unless
# - include/sbfdem/sbfdem.hpp includes every public header (all but sbfdem/testing/, any
#   detail/ directory and sbfdem/src.hpp, the compiled part of SBFDEM_SEPARATE_COMPILATION), so a
#   new header cannot be forgotten;
# - no library header includes the umbrella, nlohmann/json (CLI only), or doctest (testing/ only);
# - every function a kernel file (impl/*.ipp) defines is a kernel (SBFDEM_KERNEL, SBFDEM_KERNEL_DEF)
#   or a template: an inline function there would be compiled by every header-only user.
cmake_minimum_required(VERSION 3.25)
file(GLOB_RECURSE headers RELATIVE ${INCLUDE_DIR} ${INCLUDE_DIR}/sbfdem/*.hpp)
file(STRINGS ${INCLUDE_DIR}/sbfdem/sbfdem.hpp umbrella_lines REGEX "^#include ")
set(included "")
foreach(line IN LISTS umbrella_lines)
  if(line MATCHES "^#include [\"<]([^\">]+)[\">]")
    list(APPEND included ${CMAKE_MATCH_1})
  endif()
endforeach()

set(problems "")
foreach(h IN LISTS headers)
  if(h STREQUAL "sbfdem/sbfdem.hpp")
    continue()
  endif()
  file(STRINGS ${INCLUDE_DIR}/${h} includes REGEX "^[ \t]*#[ \t]*include")
  foreach(line IN LISTS includes)
    if(line MATCHES "[\"<]sbfdem/sbfdem.hpp[\">]")
      list(APPEND problems "${h} includes the umbrella sbfdem/sbfdem.hpp (users only)")
    elseif(line MATCHES "[\"<]nlohmann/")
      list(APPEND problems "${h} includes nlohmann/json (allowed in the CLI only)")
    elseif(line MATCHES "[\"<]doctest/" AND NOT h MATCHES "^sbfdem/testing/")
      list(APPEND problems "${h} includes doctest (allowed under sbfdem/testing/ only)")
    endif()
  endforeach()
  if(NOT h MATCHES "^sbfdem/testing/" AND NOT h MATCHES "/detail/" AND NOT h STREQUAL "sbfdem/src.hpp"
     AND NOT h IN_LIST included)
    list(APPEND problems "sbfdem/sbfdem.hpp misses ${h}: add #include \"${h}\" (sorted)")
  endif()
endforeach()

# Every namespace-scope function defined in a kernel file (impl/*.ipp) is a kernel (a template
# when header-only, so a translation unit compiles only the kernels it calls; core/config.hpp) or
# a template; `inline` is refused there because it would be compiled wherever the header is included.
file(GLOB_RECURSE kernels RELATIVE ${INCLUDE_DIR} ${INCLUDE_DIR}/sbfdem/*.ipp)
foreach(k IN LISTS kernels)
  file(STRINGS ${INCLUDE_DIR}/${k} lines)
  set(previous "")
  foreach(line IN LISTS lines)
    if(line MATCHES "^[A-Za-z_][A-Za-z0-9_:<>,*& ]* [*&]?[A-Za-z_][A-Za-z0-9_:]*\\("
       AND NOT line MATCHES "^(SBFDEM_KERNEL|SBFDEM_KERNEL_DEF|template|namespace|using|struct|class|enum|return|static_assert) "
       AND NOT previous MATCHES "^template")
      list(APPEND problems "${k}: a function defined without SBFDEM_KERNEL or SBFDEM_KERNEL_DEF: ${line}")
    endif()
    set(previous "${line}")
  endforeach()
endforeach()

if(problems)
  list(JOIN problems "\n  " text)
  message(FATAL_ERROR "header include checks failed:\n  ${text}")
endif()
list(LENGTH included n)
message(STATUS "umbrella includes all ${n} public headers; no forbidden includes")
