find_package(benchmark REQUIRED)

# benchmarks/bench_<module>.cpp becomes the executable bench_<module>.
file(GLOB SBFDEM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
# bench_box2d (the DEM comparison with Box2D 2.4.1) only where box2d is installed: not a dependency.
find_package(box2d 2.4 CONFIG QUIET)
if(NOT box2d_FOUND)
  message(STATUS "box2d not found: bench_box2d (the Box2D comparison) is skipped")
  list(FILTER SBFDEM_BENCH_SOURCES EXCLUDE REGEX "/bench_box2d\\.cpp$")
endif()
foreach(source IN LISTS SBFDEM_BENCH_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  if(name STREQUAL "bench_grain_element")
    # Times the S-element kernels one by one (sbfem::detail::): header-only, with the flags of
    # sbfdem_compiled. Built on request only (`--target bench_grain_element`): compiling the
    # kernels once more costs 115 s of CPU, an eighth of the test command's build.
    set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL ON)
    target_link_libraries(${name} PRIVATE sbfdem::sbfdem)
    sbfdem_test_options(${name})
  else()
    target_link_libraries(${name} PRIVATE sbfdem_compiled benchmark::benchmark)
    sbfdem_project_options(${name})
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
# bench_dem's pile runs under parallel::openmp_threads (the thread-scaling table): needs OpenMP.
if(TARGET sbfdem::openmp)
  target_link_libraries(bench_dem PRIVATE sbfdem::openmp)
else()
  message(STATUS "OpenMP not found: bench_dem is skipped")
  set_target_properties(bench_dem PROPERTIES EXCLUDE_FROM_ALL TRUE)
endif()
if(TARGET bench_box2d)
  target_link_libraries(bench_box2d PRIVATE box2d::box2d)
endif()
