find_package(nlohmann_json 3 REQUIRED)

# The command-line program `sbfdem`: one tool, one --help, a subcommand per capability. The
# subcommands (and their input checks, sbfdem/input_check.hpp) are one object library, compiled
# once and linked by the program, the corpus replay and the fuzz targets (tests/fuzz/): the
# readers were compiled again for each of those (119 s of CPU for the replay in Release).
add_library(sbfdem_cli_commands OBJECT sbfdem/cmd_run.cpp sbfdem/cmd_element.cpp sbfdem/cmd_experiments.cpp)
target_link_libraries(sbfdem_cli_commands PUBLIC sbfdem_compiled nlohmann_json::nlohmann_json)
# The program shares the simulation loops among threads (--threads, sbfdem/threads_option.hpp);
# without OpenMP (e.g. clang without libomp) it runs them on one thread.
if(TARGET sbfdem::openmp)
  target_link_libraries(sbfdem_cli_commands PUBLIC sbfdem::openmp)
else()
  message(STATUS "OpenMP not found: the sbfdem program runs on one thread")
endif()
sbfdem_project_options(sbfdem_cli_commands)
add_executable(sbfdem_cli sbfdem/main.cpp)
set_target_properties(sbfdem_cli PROPERTIES OUTPUT_NAME sbfdem)
target_link_libraries(sbfdem_cli PRIVATE sbfdem_cli_commands)
sbfdem_project_options(sbfdem_cli)

# The two example programs; the sanitizer job of .ci/run skips them: the oedometer protocol runs
# there inside test_experiments_biaxial, a user's own criterion inside test_breakage (tresca).
option(SBFDEM_EXAMPLE_PROGRAMS "With the examples: custom_experiment and oedometer, and their tests" ON)
if(NOT SBFDEM_EXAMPLE_PROGRAMS)
  return()
endif()

# A custom experiment (own loading path and breakage criterion) in under 50 lines; CI runs it with
# a tiny step count.
add_executable(custom_experiment custom_experiment.cpp)
target_link_libraries(custom_experiment PRIVATE sbfdem_compiled)
sbfdem_project_options(custom_experiment)
if(SBFDEM_BUILD_TESTS)
  add_test(NAME custom_experiment COMMAND custom_experiment 200)
endif()

# An oedometer test from the public experiment parts (oedometer.hpp: 38 lines of user code); the
# test runs it on a 0.1 m specimen and fails when a check of the program fails.
add_executable(oedometer oedometer.cpp)
target_link_libraries(oedometer PRIVATE sbfdem_compiled)
sbfdem_project_options(oedometer)
if(SBFDEM_BUILD_TESTS)
  add_test(NAME oedometer COMMAND oedometer 0.1)
endif()
