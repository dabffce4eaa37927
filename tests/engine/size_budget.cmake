# Fails if the .text of libhso.a grows past the budget: run as
#   cmake -DSIZE=size -DLIBRARY=libhso.a -DBUDGET=bytes [-DLEVELS="scalar avx2"] -P size_budget.cmake
# LEVELS (the kernels built, HSO_SIMD_LEVELS) only names the configuration in the messages.
# `size -t` prints one line per object and a TOTALS line whose first column is .text.
execute_process(COMMAND ${SIZE} -t ${LIBRARY} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${SIZE} -t ${LIBRARY} failed (${rc})")
endif()
string(REGEX MATCH "[ \t]*([0-9]+)[ \t]+[0-9]+[ \t]+[0-9]+[ \t]+[0-9]+[ \t]+[0-9a-f]+[ \t]+\\(TOTALS\\)" line "${out}")
if(NOT line)
  message(FATAL_ERROR "no TOTALS line in the output of size:\n${out}")
endif()
set(text ${CMAKE_MATCH_1})
message(STATUS "libhso.a .text = ${text} bytes, budget ${BUDGET} bytes (kernels: ${LEVELS})")
if(text GREATER BUDGET)
  message(FATAL_ERROR "libhso.a .text is ${text} bytes, over the budget of ${BUDGET} bytes (kernels: ${LEVELS}). "
                      "If the growth is wanted, raise hso_text_* in tests/engine/CMakeLists.txt and the figure in README.md.")
endif()
