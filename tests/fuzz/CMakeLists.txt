# Fuzzing the readers of the `sbfdem` subcommands (tests/fuzz/README.md).
#
# Normal build (any compiler): sbfdem_fuzz_replay, and the ctest test fuzz_replay that feeds the
# seed corpus (corpus/<command>/) to each reader and checks the outcomes of corpus/expected.tsv.
# SBFDEM_FUZZ=ON (clang++ with Debian's libclang-rt-14-dev): one libFuzzer target per reader,
# fuzz_run, fuzz_element, fuzz_biaxial and fuzz_crush, with AddressSanitizer and UBSan.
if(NOT TARGET sbfdem_cli)
  return()  # the readers live with the program (SBFDEM_BUILD_EXAMPLES=ON)
endif()
find_package(nlohmann_json 3 REQUIRED)
set(SBFDEM_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

set(SBFDEM_FUZZ_CHECKS checks.cpp read_run.cpp read_element.cpp read_biaxial.cpp read_crush.cpp)
# The sanitizer job of .ci/run turns the replay off: its fuzzing step runs the same corpus first,
# under ASan and UBSan too.
option(SBFDEM_FUZZ_REPLAY "With the tests and examples: the corpus replay test fuzz_replay" ON)
if(SBFDEM_FUZZ_REPLAY)
add_executable(sbfdem_fuzz_replay replay.cpp ${SBFDEM_FUZZ_CHECKS})
target_link_libraries(sbfdem_fuzz_replay PRIVATE sbfdem_cli_commands)
target_include_directories(sbfdem_fuzz_replay PRIVATE ${PROJECT_SOURCE_DIR}/examples/sbfdem)
sbfdem_project_options(sbfdem_fuzz_replay)
add_test(NAME fuzz_replay COMMAND sbfdem_fuzz_replay ${SBFDEM_FUZZ_CORPUS})
set_tests_properties(fuzz_replay PROPERTIES TIMEOUT 300)
endif()

if(SBFDEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SBFDEM_FUZZ=ON needs clang++ (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # The readers and the library's kernels, all instrumented (assertions stay on: no NDEBUG, so a
  # failed Eigen or libstdc++ check is a crash). The kernels are the program's sbfdem_compiled
  # itself, instrumented here for edge coverage as well (not for libFuzzer's comparison tracing,
  # a call at every comparison, which the tests linking it would pay too): a build with the
  # sanitizer flags everywhere and SBFDEM_FUZZ=ON (the sanitizer job of .ci/run) compiles them
  # once for its tests and its fuzzers. Whatever links sbfdem_compiled links the sanitizer runtimes.
  set(fuzz_flags -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                 -D_GLIBCXX_ASSERTIONS -O1 -gline-tables-only)
  target_compile_options(sbfdem_compiled PRIVATE ${fuzz_flags} -fsanitize-coverage=inline-8bit-counters,pc-table)
  target_link_options(sbfdem_compiled INTERFACE -fsanitize=address,undefined)
  # The readers are the program's subcommand objects (examples/CMakeLists.txt), instrumented for
  # edge coverage like the kernels: compiled once for the program's tests and the fuzzers.
  target_compile_options(sbfdem_cli_commands PRIVATE ${fuzz_flags} -fsanitize-coverage=inline-8bit-counters,pc-table)
  add_library(sbfdem_fuzz_checks OBJECT ${SBFDEM_FUZZ_CHECKS})
  target_link_libraries(sbfdem_fuzz_checks PUBLIC sbfdem_cli_commands)
  target_include_directories(sbfdem_fuzz_checks PRIVATE ${PROJECT_SOURCE_DIR}/examples/sbfdem)
  target_compile_options(sbfdem_fuzz_checks PRIVATE ${fuzz_flags} -fsanitize=fuzzer-no-link)
  sbfdem_project_options(sbfdem_fuzz_checks)
  foreach(command IN ITEMS run element biaxial crush)
    add_executable(fuzz_${command} fuzz_target.cpp $<TARGET_OBJECTS:sbfdem_fuzz_checks>)
    target_link_libraries(fuzz_${command} PRIVATE sbfdem_cli_commands)
    target_compile_definitions(fuzz_${command} PRIVATE SBFDEM_FUZZ_READER="${command}")
    target_compile_options(fuzz_${command} PRIVATE ${fuzz_flags} -fsanitize=fuzzer)
    target_link_options(fuzz_${command} PRIVATE -fsanitize=fuzzer,address,undefined)
    sbfdem_project_options(fuzz_${command})
  endforeach()
endif()
