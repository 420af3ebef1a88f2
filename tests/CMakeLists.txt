find_package(doctest REQUIRED)

# One doctest main shared by every test executable (tests are built from sources, never from a
# static library, so no test case is silently dropped).
add_library(sbfdem_test_main OBJECT main.cpp)
target_link_libraries(sbfdem_test_main PUBLIC sbfdem_compiled doctest::doctest)
sbfdem_test_options(sbfdem_test_main)

# One file per module: tests/test_<module>.cpp becomes the executable test_<module>, registered
# with CTest as <module>. In a Release build the test programs compile at -O1 instead of -O3: the
# same results (no fast-math, and contraction is off) for less compile time, which CI pays more
# often than run time (test_checkpoint: 46.2 s of CPU to compile at -O2, 33.1 s at -O1; it runs in
# 1.07 s and 1.47 s; -O2 saved 16 % against -O3). The library's kernels (sbfdem_compiled) and the
# `sbfdem` program stay at the build type's flags.
file(GLOB SBFDEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# test_parallel runs the host under parallel::openmp_threads: only where OpenMP is found.
if(NOT TARGET sbfdem::openmp)
  message(STATUS "OpenMP not found: tests/test_parallel.cpp is skipped")
  list(FILTER SBFDEM_TEST_SOURCES EXCLUDE REGEX "/test_parallel\\.cpp$")
endif()
foreach(source IN LISTS SBFDEM_TEST_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  string(REGEX REPLACE "^test_" "" module ${name})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE sbfdem_test_main sbfdem_compiled doctest::doctest)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  sbfdem_test_options(${name})
  # The tests that only drive the `sbfdem` program (cli_*, except cli_input, which runs the readers
  # in-process) spend their run time in the program, so they compile at -O0 in every build
  # (test_cli_run, g++: 14.1 s of CPU at -O1, 7.4 s at -O0; 2026-12-20).
  if(module MATCHES "^cli_" AND NOT module STREQUAL "cli_input")
    target_compile_options(${name} PRIVATE -O0)
  else()
    target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  endif()
  add_test(NAME ${module} COMMAND ${name})
  # tests/test_cli_<command>.cpp drive the `sbfdem` program, found through SBFDEM_CLI_PATH.
  if(module MATCHES "^cli_")
    if(NOT TARGET sbfdem_cli)
      message(FATAL_ERROR "${name} needs SBFDEM_BUILD_EXAMPLES=ON (the sbfdem program)")
    endif()
    target_compile_definitions(${name} PRIVATE SBFDEM_CLI_PATH="$<TARGET_FILE:sbfdem_cli>")
    add_dependencies(${name} sbfdem_cli)
  endif()
endforeach()

if(TARGET test_parallel)
  target_link_libraries(test_parallel PRIVATE sbfdem::openmp)
endif()

# The readers' fuzz targets and the replay of their seed corpus (tests/fuzz/README.md).
add_subdirectory(fuzz)

include(package_tests.cmake OPTIONAL)

# With no timing history (a fresh clone: CI), ctest -j starts the tests in the order of their COST,
# costliest first, so that the long ones overlap instead of finishing last. COST: the seconds each
# took, per build (the sanitizer build's slowest tests are others). Release: `ctest -j2` of
# 2026-12-20 at a load of about 7 (2-3x the idle times), 381 s, where cli_regression (103 s),
# parallel (93 s) and simulation (54 s) had no COST and started in the second half, after the
# package tests (COST 100 then, 62 s each) and experiments_biaxial (201 s). ASan + UBSan: the
# idle ctest of 0dab86f (.ci/run), scaled for the shorter sanitizer cases since (CPU measured
# before and after: breakage_model 78.4 -> 48.6 s, breakage_stress 67.3 -> 21.5 s).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=address")
  # The walls of `ctest -j2` in .ci/run of 2026-12-20 (242d63b, 366 s), sbfem after its shorter
  # sanitizer cases (147 s there; 85 s alone after).
  set(test_costs cli_checkpoint 112 experiments_biaxial 103 sbfem 85 cli_run 77 breakage_model 65
                 cli_regression 40 checkpoint 22 breakage_stress 20)
else()
  set(test_costs experiments_biaxial 200 cli_regression 103 parallel 93 package_install 65
                 package_find_package 63 package_add_subdirectory 62 simulation 54 sbfem 45
                 cli_checkpoint 34 breakage_model 31)
endif()
while(test_costs)
  list(POP_FRONT test_costs test cost)
  if(TEST ${test})
    set_tests_properties(${test} PROPERTIES COST ${cost})
  endif()
endwhile()
