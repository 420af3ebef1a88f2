# Flags for sbfdem's own targets only (tests, examples, benchmarks); never put on sbfdem::sbfdem.
function(sbfdem_project_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
endfunction()

# Tests also pin floating-point contraction so results are bitwise reproducible.
function(sbfdem_test_options target)
  sbfdem_project_options(${target})
  target_compile_options(${target} PRIVATE -ffp-contract=off)
endfunction()
