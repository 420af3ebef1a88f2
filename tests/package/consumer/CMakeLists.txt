# A user's project: consumes sbfdem either from an installed copy (find_package) or from the source
# tree (add_subdirectory), as chosen by SBFDEM_CONSUME. Driven by ../consumer.cmake from ctest.
cmake_minimum_required(VERSION 3.25)
project(sbfdem_consumer LANGUAGES CXX)

set(SBFDEM_CONSUME "find_package" CACHE STRING "find_package or add_subdirectory")
if(SBFDEM_CONSUME STREQUAL "find_package")
  # The version file must refuse an incompatible request before accepting the right one.
  find_package(sbfdem 0.2 CONFIG QUIET)
  if(sbfdem_FOUND)
    message(FATAL_ERROR "find_package(sbfdem 0.2) accepted version ${sbfdem_VERSION}")
  endif()
  find_package(sbfdem 0.1 CONFIG REQUIRED)
  string(FIND "${sbfdem_DIR}" "${SBFDEM_EXPECTED_PREFIX}/" at)
  if(NOT at EQUAL 0)
    message(FATAL_ERROR "found sbfdem in ${sbfdem_DIR}, not under ${SBFDEM_EXPECTED_PREFIX}")
  endif()
elseif(SBFDEM_CONSUME STREQUAL "add_subdirectory")
  add_subdirectory(${SBFDEM_SOURCE_DIR} sbfdem)
  # Not the top-level project: sbfdem must add its library (and, where OpenMP is found, the
  # optional sbfdem_openmp = sbfdem::openmp) and nothing else (no tests, examples, benchmarks or
  # header checks of its own in the user's build).
  get_property(targets DIRECTORY ${SBFDEM_SOURCE_DIR} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${SBFDEM_SOURCE_DIR} PROPERTY SUBDIRECTORIES)
  list(REMOVE_ITEM targets sbfdem_openmp)
  if(NOT targets STREQUAL "sbfdem" OR subdirs)
    message(FATAL_ERROR "add_subdirectory(sbfdem) added targets '${targets}', directories '${subdirs}'")
  endif()
else()
  message(FATAL_ERROR "SBFDEM_CONSUME must be find_package or add_subdirectory, not '${SBFDEM_CONSUME}'")
endif()

# Nothing but include directories, the standard and dependency targets on the interface.
foreach(property INTERFACE_COMPILE_OPTIONS INTERFACE_COMPILE_DEFINITIONS INTERFACE_LINK_OPTIONS)
  get_target_property(value sbfdem::sbfdem ${property})
  if(value)
    message(FATAL_ERROR "sbfdem::sbfdem carries ${property} '${value}'")
  endif()
endforeach()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE sbfdem::sbfdem)
# A strict user: sbfdem's headers must compile warning-free in their build too.
target_compile_options(consumer PRIVATE -Wall -Wextra -Wpedantic -Werror)
