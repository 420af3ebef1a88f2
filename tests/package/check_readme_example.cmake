# cmake -DREADME=<README.md> -DEXAMPLE=<tests/package/consumer/main.cpp> -P check_readme_example.cmake
# The usage example in the README is the code block after the line
# "<!-- example: tests/package/consumer/main.cpp -->"; it must equal that file, which both package
# consumers compile and run, so the README's example is known to compile and to be right.
cmake_minimum_required(VERSION 3.25)
file(READ ${README} readme)
set(marker "<!-- example: tests/package/consumer/main.cpp -->\n```cpp\n")
string(FIND "${readme}" "${marker}" begin)
if(begin EQUAL -1)
  message(FATAL_ERROR "${README} has no line '<!-- example: tests/package/consumer/main.cpp -->' "
                      "followed by a ```cpp block")
endif()
string(LENGTH "${marker}" length)
math(EXPR begin "${begin} + ${length}")
string(SUBSTRING "${readme}" ${begin} -1 rest)
string(FIND "${rest}" "```" end)
string(SUBSTRING "${rest}" 0 ${end} block)
file(READ ${EXAMPLE} example)
if(NOT block STREQUAL example)
  message(FATAL_ERROR "the README's usage example differs from ${EXAMPLE}; keep them identical.\n"
                      "README:\n${block}\nfile:\n${example}")
endif()
message(STATUS "README example matches ${EXAMPLE}")
