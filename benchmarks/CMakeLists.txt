find_package(benchmark REQUIRED)

# benchmarks/bench_<module>.cpp becomes the executable bench_<module>.
file(GLOB SBFDEM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source IN LISTS SBFDEM_BENCH_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE sbfdem::sbfdem benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  sbfdem_project_options(${name})
endforeach()
