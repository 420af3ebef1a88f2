find_package(doctest REQUIRED)

# One doctest main shared by every test executable (tests are built from sources, never from a
# static library, so no test case is silently dropped).
add_library(sbfdem_test_main OBJECT main.cpp)
target_link_libraries(sbfdem_test_main PUBLIC sbfdem_compiled doctest::doctest)
sbfdem_test_options(sbfdem_test_main)

# One file per module: tests/test_<module>.cpp becomes the executable test_<module>, registered
# with CTest as <module>. In a Release build the test programs compile at -O2 instead of -O3: 16 %
# less compile time (test_dem_contact: 14.6 against 17.4 s), the same results (no fast-math, and
# contraction is off); the library's kernels (sbfdem_compiled) stay at the build type's flags.
file(GLOB SBFDEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source IN LISTS SBFDEM_TEST_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  string(REGEX REPLACE "^test_" "" module ${name})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE sbfdem_test_main sbfdem_compiled doctest::doctest)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  sbfdem_test_options(${name})
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O2>)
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

# test_parallel runs the host under parallel::openmp_threads (GCC's libgomp). A compiler without
# OpenMP (clang without libomp: the fuzz build of .ci/run, which builds no test) leaves it out and
# ctest lists it as disabled.
if(TARGET test_parallel)
  if(TARGET sbfdem::openmp)
    target_link_libraries(test_parallel PRIVATE sbfdem::openmp)
  else()
    message(WARNING "no OpenMP found: test_parallel is not built and its test is disabled")
    set_target_properties(test_parallel PROPERTIES EXCLUDE_FROM_ALL ON)
    set_tests_properties(parallel PROPERTIES DISABLED ON)
  endif()
endif()

# With no timing history (a fresh build), ctest -j starts the costliest tests first so that the
# long ones overlap instead of finishing last.
foreach(slow IN ITEMS sbfem experiments_biaxial breakage_model)
  if(TEST ${slow})
    set_tests_properties(${slow} PROPERTIES COST 50)
  endif()
endforeach()

# The readers' fuzz targets and the replay of their seed corpus (tests/fuzz/README.md).
add_subdirectory(fuzz)

include(package_tests.cmake OPTIONAL)
