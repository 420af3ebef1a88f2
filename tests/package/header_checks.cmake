# Header hygiene, generated at configure time from a glob of include/ (CONFIGURE_DEPENDS, so a
# header added later is picked up by the next build):
# - sbfdem_header_checks: every public header compiled alone in its own translation unit, and
#   included twice (include guard). A build-only target, part of `all`. Compiled in the
#   separate-compilation mode, where a header is only its declarations (the kernels' .ipp files
#   are not included), so a header that leans on its .ipp for an include fails here.
# - headers_link: a header-only program (the users' default mode, core/config.hpp). link_a.cpp and
#   link_b.cpp each include every header, so a function or variable defined in a header without
#   `inline` makes the link fail; link_kernels.cpp calls every kernel, so each is instantiated,
#   compiled and run in its header-only form. Running it checks version.hpp against
#   project(VERSION) and the kernels' patch-test error. That a kernel file defines only kernels
#   and templates is checked by `headers_umbrella`.
set(include_dir ${PROJECT_SOURCE_DIR}/include)
set(generated ${CMAKE_CURRENT_BINARY_DIR}/header_checks)
file(GLOB_RECURSE SBFDEM_PUBLIC_HEADERS CONFIGURE_DEPENDS RELATIVE ${include_dir}
     ${include_dir}/sbfdem/*.hpp)
# src.hpp is the compiled part of SBFDEM_SEPARATE_COMPILATION, built by sbfdem_compiled.
list(REMOVE_ITEM SBFDEM_PUBLIC_HEADERS sbfdem/src.hpp)

set(alone_sources "")
set(include_all "")
foreach(header IN LISTS SBFDEM_PUBLIC_HEADERS)
  string(REGEX REPLACE "\\.hpp$" ".cpp" source ${generated}/alone/${header})
  # file(CONFIGURE) rewrites only on change, so re-configuring rebuilds nothing.
  file(CONFIGURE OUTPUT ${source} @ONLY
       CONTENT "// Generated: ${header} must compile alone.\n#include \"${header}\"\n#include \"${header}\"\n")
  list(APPEND alone_sources ${source})
  string(APPEND include_all "#include \"${header}\"\n")
endforeach()

add_library(sbfdem_header_checks OBJECT ${alone_sources})
# doctest: only for the helpers under sbfdem/testing/ (checked by the `headers_umbrella` test).
target_link_libraries(sbfdem_header_checks PRIVATE sbfdem::sbfdem doctest::doctest)
sbfdem_test_options(sbfdem_header_checks)
# Compile-only checks: optimising would only cost CI time.
target_compile_options(sbfdem_header_checks PRIVATE -O0)
target_compile_definitions(sbfdem_header_checks PRIVATE SBFDEM_SEPARATE_COMPILATION)

foreach(tu IN ITEMS a b)
  file(CONFIGURE OUTPUT ${generated}/link_${tu}.cpp @ONLY
       CONTENT "// Generated: every public header, for the link test.\n${include_all}\nint sbfdem_link_tu_${tu}() { return sbfdem::version_major * 100 + sbfdem::version_minor; }\n")
endforeach()
add_executable(sbfdem_headers_link ${CMAKE_CURRENT_LIST_DIR}/link_main.cpp ${CMAKE_CURRENT_LIST_DIR}/link_kernels.cpp
               ${generated}/link_a.cpp ${generated}/link_b.cpp)
target_link_libraries(sbfdem_headers_link PRIVATE sbfdem::sbfdem doctest::doctest)
target_compile_definitions(sbfdem_headers_link PRIVATE
  SBFDEM_PROJECT_VERSION_MAJOR=${PROJECT_VERSION_MAJOR} SBFDEM_PROJECT_VERSION_MINOR=${PROJECT_VERSION_MINOR}
  SBFDEM_PROJECT_VERSION_PATCH=${PROJECT_VERSION_PATCH} SBFDEM_PROJECT_VERSION_STRING="${PROJECT_VERSION}")
sbfdem_test_options(sbfdem_headers_link)
target_compile_options(sbfdem_headers_link PRIVATE -O1)  # the kernels compile faster than at -O0 (90 s, 107 s)
add_test(NAME headers_link COMMAND sbfdem_headers_link)
