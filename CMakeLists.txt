cmake_minimum_required(VERSION 3.25)
project(sbfdem VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only combined scaled boundary finite-discrete element method (SBFDEM)")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(SBFDEM_BUILD_TESTS "Build the sbfdem tests" ${PROJECT_IS_TOP_LEVEL})
option(SBFDEM_BUILD_EXAMPLES "Build the sbfdem command-line program and examples" ${PROJECT_IS_TOP_LEVEL})
option(SBFDEM_BUILD_BENCHMARKS "Build the sbfdem benchmarks (needs Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})
option(SBFDEM_INSTALL "Generate the install target" ${PROJECT_IS_TOP_LEVEL})
option(SBFDEM_HEADER_CHECKS "With the tests: compile every public header alone, and a link test" ${PROJECT_IS_TOP_LEVEL})
option(SBFDEM_PACKAGE_TESTS "With the tests: build consumer projects against an installed copy and with add_subdirectory" ${PROJECT_IS_TOP_LEVEL})
option(SBFDEM_FUZZ "With the tests and examples: the libFuzzer targets of the readers (clang++ only; tests/fuzz/README.md)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)

add_library(sbfdem INTERFACE)
add_library(sbfdem::sbfdem ALIAS sbfdem)
target_include_directories(sbfdem INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(sbfdem INTERFACE cxx_std_17)
target_link_libraries(sbfdem INTERFACE Eigen3::Eigen Boost::headers)

# sbfdem::openmp: sbfdem with OpenMP, for a program whose traits pick
# sbfdem::parallel::openmp_threads (GCC: libgomp). sbfdem::sbfdem itself never needs OpenMP.
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  add_library(sbfdem_openmp INTERFACE)
  add_library(sbfdem::openmp ALIAS sbfdem_openmp)
  set_target_properties(sbfdem_openmp PROPERTIES EXPORT_NAME openmp)
  target_link_libraries(sbfdem_openmp INTERFACE sbfdem OpenMP::OpenMP_CXX)
endif()

if(SBFDEM_INSTALL)
  install(TARGETS sbfdem EXPORT sbfdemTargets)
  if(TARGET sbfdem_openmp)
    install(TARGETS sbfdem_openmp EXPORT sbfdemTargets)
  endif()
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set(SBFDEM_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/sbfdem)
  install(EXPORT sbfdemTargets NAMESPACE sbfdem:: DESTINATION ${SBFDEM_CMAKE_DIR})
  configure_package_config_file(cmake/sbfdemConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/sbfdemConfig.cmake INSTALL_DESTINATION ${SBFDEM_CMAKE_DIR})
  # Header-only: the version file must not depend on the consumer's pointer size.
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sbfdemConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sbfdemConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/sbfdemConfigVersion.cmake
          DESTINATION ${SBFDEM_CMAKE_DIR})
endif()

if(SBFDEM_BUILD_TESTS OR SBFDEM_BUILD_EXAMPLES OR SBFDEM_BUILD_BENCHMARKS)
  include(cmake/sbfdem_warnings.cmake)
  # Our own programs compile the S-element kernels once (SBFDEM_SEPARATE_COMPILATION, see
  # include/sbfdem/core/config.hpp) instead of in each of their translation units; the header-only
  # mode users get by default is checked by the header checks and the package tests.
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/sbfdem_src.cpp
       CONTENT "#include <sbfdem/src.hpp>\n")
  add_library(sbfdem_compiled STATIC ${CMAKE_CURRENT_BINARY_DIR}/sbfdem_src.cpp)
  target_link_libraries(sbfdem_compiled PUBLIC sbfdem::sbfdem)
  target_compile_definitions(sbfdem_compiled PUBLIC SBFDEM_SEPARATE_COMPILATION)
  sbfdem_test_options(sbfdem_compiled)  # -ffp-contract=off, as the tests that link it
endif()
if(SBFDEM_BUILD_TESTS)
  enable_testing()
endif()
# examples/ before tests/: tests of the command-line program need its target.
if(SBFDEM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SBFDEM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SBFDEM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
