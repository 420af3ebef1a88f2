# cmake -DBUILD_DIR=<sbfdem build tree> -DPREFIX=<fresh prefix> -DINCLUDE_DIR=<source include/>
#       -DINSTALL_INCLUDEDIR=include -DINSTALL_CMAKEDIR=share/cmake/sbfdem -P install.cmake
# Installs the header-only package into PREFIX and checks what landed there: every public header,
# the CMake config, version and targets files, and nothing else.
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install ${BUILD_DIR} --prefix ${PREFIX} failed (${rc})")
endif()

file(GLOB_RECURSE headers RELATIVE ${INCLUDE_DIR} ${INCLUDE_DIR}/*)
set(expected "")
foreach(h IN LISTS headers)
  list(APPEND expected ${INSTALL_INCLUDEDIR}/${h})
endforeach()
foreach(f IN ITEMS sbfdemConfig sbfdemConfigVersion sbfdemTargets)
  list(APPEND expected ${INSTALL_CMAKEDIR}/${f}.cmake)
endforeach()
file(GLOB_RECURSE installed RELATIVE ${PREFIX} ${PREFIX}/*)
list(SORT expected)
list(SORT installed)
if(NOT installed STREQUAL expected)
  set(missing ${expected})
  list(REMOVE_ITEM missing ${installed})
  set(extra ${installed})
  list(REMOVE_ITEM extra ${expected})
  message(FATAL_ERROR "installed tree differs from the expected one:\n"
                      "  missing: ${missing}\n  unexpected: ${extra}")
endif()
list(LENGTH installed n)
message(STATUS "installed ${n} files into ${PREFIX}")
