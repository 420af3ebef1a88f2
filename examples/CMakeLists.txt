find_package(nlohmann_json 3 REQUIRED)

# The command-line program `sbfdem`: one tool, one --help, a subcommand per capability.
add_executable(sbfdem_cli sbfdem/main.cpp sbfdem/cmd_run.cpp sbfdem/cmd_element.cpp
                          sbfdem/cmd_experiments.cpp)
set_target_properties(sbfdem_cli PROPERTIES OUTPUT_NAME sbfdem)
# The program shares the simulation loops among threads (--threads, sbfdem/threads_option.hpp).
# Without OpenMP (e.g. clang without libomp, as in the fuzz build of .ci/run) it runs on one thread.
if(TARGET sbfdem::openmp)
  target_link_libraries(sbfdem_cli PRIVATE sbfdem::openmp)
else()
  message(WARNING "no OpenMP found: the sbfdem program will run its simulations on one thread")
endif()
target_link_libraries(sbfdem_cli PRIVATE sbfdem_compiled nlohmann_json::nlohmann_json)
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
