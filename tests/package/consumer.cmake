# cmake -DMODE=find_package|add_subdirectory -DWORK_DIR=... [-DPREFIX=...] -DSBFDEM_SOURCE_DIR=...
#       -DGENERATOR=... -DMAKE_PROGRAM=... -DCXX_COMPILER=... -DBUILD_TYPE=... -DCXX_FLAGS=...
#       -P consumer.cmake
# Configures, builds and runs the consumer project in a fresh build directory, with the same
# compiler and flags as the sbfdem build (so the sanitizer build checks the consumer too).
cmake_minimum_required(VERSION 3.25)
set(binary_dir ${WORK_DIR}/${MODE})
file(REMOVE_RECURSE ${binary_dir})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer (${MODE}): ${what} failed (${rc})")
  endif()
endfunction()

run(configure ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR}/consumer -B ${binary_dir}
    -G ${GENERATOR} -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    -DCMAKE_BUILD_TYPE=${BUILD_TYPE} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
    -DSBFDEM_CONSUME=${MODE} -DCMAKE_PREFIX_PATH=${PREFIX} -DSBFDEM_EXPECTED_PREFIX=${PREFIX}
    -DSBFDEM_SOURCE_DIR=${SBFDEM_SOURCE_DIR})
run(build ${CMAKE_COMMAND} --build ${binary_dir})
run(run ${binary_dir}/consumer)
