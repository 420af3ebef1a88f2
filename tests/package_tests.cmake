# Package tests (included by tests/CMakeLists.txt): sbfdem as its users see it.
set(package_dir ${CMAKE_CURRENT_SOURCE_DIR}/package)
set(package_work ${CMAKE_CURRENT_BINARY_DIR}/package)

# Every public header is in the umbrella; no header includes what it must not.
add_test(NAME headers_umbrella
         COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include
                 -P ${package_dir}/check_includes.cmake)
# The README's usage example is the code the consumers below compile and run.
add_test(NAME readme_example
         COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md
                 -DEXAMPLE=${package_dir}/consumer/main.cpp -P ${package_dir}/check_readme_example.cmake)

# The consumers are built with this build's compiler and flags.
set(consumer_args -DSBFDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${package_work}
    -DGENERATOR=${CMAKE_GENERATOR} -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}")

if(SBFDEM_PACKAGE_TESTS AND SBFDEM_INSTALL)
  # cmake --install of this build tree into a fresh prefix, then a find_package consumer.
  set(prefix ${package_work}/prefix)
  add_test(NAME package_install
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${prefix}
                   -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include
                   -DINSTALL_INCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
                   -DINSTALL_CMAKEDIR=${SBFDEM_CMAKE_DIR} -P ${package_dir}/install.cmake)
  set_tests_properties(package_install PROPERTIES FIXTURES_SETUP sbfdem_installed)
  add_test(NAME package_find_package
           COMMAND ${CMAKE_COMMAND} -DMODE=find_package -DPREFIX=${prefix} ${consumer_args}
                   -P ${package_dir}/consumer.cmake)
  set_tests_properties(package_find_package PROPERTIES FIXTURES_REQUIRED sbfdem_installed)
endif()
if(SBFDEM_PACKAGE_TESTS)
  add_test(NAME package_add_subdirectory
           COMMAND ${CMAKE_COMMAND} -DMODE=add_subdirectory ${consumer_args}
                   -P ${package_dir}/consumer.cmake)
endif()

if(SBFDEM_HEADER_CHECKS)
  include(${package_dir}/header_checks.cmake)
endif()
