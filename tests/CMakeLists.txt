# The test suite: doctest suites for the engine, a plain C99 test of the public header, and
# command-line tests of the tools.
find_package(doctest REQUIRED)

if(NOT TARGET hso_tools_io)
  message(FATAL_ERROR "the tests need zlib (for reading the shared datasets)")
endif()

add_library(hso_test_support STATIC support/test_support.cpp)
target_include_directories(hso_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hso_test_support PUBLIC hso hso_tools_io)
target_compile_definitions(hso_test_support PRIVATE HSO_DATA_DIR="${HSO_DATA_DIR}")

# Suites that see only the public API.
add_executable(hso_api_tests
  doctest_main.cpp
  accel_identity_test.cpp
  analytic_test.cpp
  api_misuse_test.cpp
  determinism_test.cpp
  engine_memory_test.cpp)
target_link_libraries(hso_api_tests PRIVATE hso_test_support doctest::doctest)
add_test(NAME api COMMAND hso_api_tests)
set_tests_properties(api PROPERTIES LABELS "threads")

# Suites that check the engine's internal structures against brute force.
add_executable(hso_internal_tests
  doctest_main.cpp
  distance_map_test.cpp
  leap_margin_test.cpp
  octree_structure_test.cpp
  traversal_counting_test.cpp)
target_include_directories(hso_internal_tests PRIVATE ${PROJECT_SOURCE_DIR}/engine/src ${PROJECT_SOURCE_DIR}/platform/include)
target_link_libraries(hso_internal_tests PRIVATE hso_test_support doctest::doctest)
add_test(NAME internal COMMAND hso_internal_tests)

# The C99 compile-and-run test of hso.h.
add_executable(hso_c_api_test c_api_test.c)
set_target_properties(hso_c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(hso_c_api_test PRIVATE -std=c99 -pedantic -Wall -Wextra -Werror)
target_link_libraries(hso_c_api_test PRIVATE hso)
add_test(NAME c_api COMMAND hso_c_api_test)

# The allocation counter replaces malloc, which sanitizers must own.
if(HSO_SANITIZE STREQUAL "")
  add_executable(hso_no_allocation_test doctest_main.cpp no_allocation_test.cpp)
  target_link_libraries(hso_no_allocation_test PRIVATE hso_test_support doctest::doctest)
  add_test(NAME no_allocation COMMAND hso_no_allocation_test)
endif()

# The benchmark's oracle (the hso_oracle library, engine/oracle/): this suite sees its header,
# the others only the public one.
add_executable(hso_oracle_tests doctest_main.cpp oracle_test.cpp)
target_link_libraries(hso_oracle_tests PRIVATE hso_test_support hso_oracle doctest::doctest)
add_test(NAME oracle COMMAND hso_oracle_tests)
set_tests_properties(oracle PROPERTIES LABELS "threads")

# Volume file formats (NRRD, MetaImage, NIfTI-1): well-formed and malformed headers.
add_library(hso_format_fixtures STATIC formats/format_fixtures.cpp)
target_include_directories(hso_format_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hso_format_fixtures PUBLIC ZLIB::ZLIB)
add_executable(hso_formats_tests doctest_main.cpp formats_test.cpp)
target_link_libraries(hso_formats_tests PRIVATE hso_tools_io hso_format_fixtures doctest::doctest)
add_test(NAME formats COMMAND hso_formats_tests)

if(TARGET hso_tools_image)
  # Slice stacks go through OpenImageIO.
  add_executable(hso_slice_stack_tests doctest_main.cpp slice_stack_test.cpp)
  target_link_libraries(hso_slice_stack_tests PRIVATE hso_tools_image hso_format_fixtures doctest::doctest)
  add_test(NAME slice_stacks COMMAND hso_slice_stack_tests)
endif()

# The Python binding (tools/python/hso, ctypes) against the C path, bit for bit. It needs
# libhso.so (HSO_BUILD_SHARED) and a Python 3; sanitizer builds skip it, since an instrumented
# library cannot be loaded into an uninstrumented interpreter.
find_package(Python3 COMPONENTS Interpreter)
if(TARGET hso_shared AND Python3_Interpreter_FOUND AND HSO_SANITIZE STREQUAL "")
  add_executable(hso_python_reference python/python_reference.cpp)
  target_link_libraries(hso_python_reference PRIVATE hso)
  add_test(NAME python_binding
    COMMAND ${CMAKE_COMMAND} -E env HSO_LIBRARY=$<TARGET_FILE:hso_shared>
            ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_binding.py $<TARGET_FILE:hso_python_reference>)
  set_tests_properties(python_binding PROPERTIES LABELS "python")
endif()

# The static library's size budget. .text of libhso.a measured 213,444 bytes (g++ 12.2,
# Release, -O3, at commit 615fdf3); the budget adds about 23% for the engine work in flight,
# rounded up to 256 KiB. Only Release builds without sanitizers are comparable with that figure.
set(HSO_TEXT_BUDGET 262144 CACHE STRING "Largest allowed .text of libhso.a in bytes (Release builds)")
find_program(HSO_SIZE_TOOL NAMES size)
if(HSO_SIZE_TOOL AND HSO_SANITIZE STREQUAL "" AND CMAKE_BUILD_TYPE STREQUAL "Release")
  add_test(NAME library_size
    COMMAND ${CMAKE_COMMAND} -DSIZE=${HSO_SIZE_TOOL} -DLIBRARY=$<TARGET_FILE:hso> -DBUDGET=${HSO_TEXT_BUDGET}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/size_budget.cmake)
endif()

# The command-line tools: hso-info, hso-render --turntable, hso-diff, slice stacks.
if(TARGET hso-render AND TARGET hso-info AND TARGET hso-diff AND Python3_Interpreter_FOUND)
  add_test(NAME tools_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli_test.sh $<TARGET_FILE_DIR:hso-render>)
endif()

# Hard cases for numerical stability (issue 5): every accelerator x leap x resume equals NONE
# bit for bit, with bounded work, on degenerate directions, geometry, volumes, data, transfer
# functions and steps. Public API only.
add_executable(hso_hard_cases_tests doctest_main.cpp hard_cases_test.cpp)
target_link_libraries(hso_hard_cases_tests PRIVATE hso_test_support doctest::doctest)
add_test(NAME hard_cases COMMAND hso_hard_cases_tests)

# Hostile input for hso-render (issue 5): corrupt, truncated and lying files, bad transfer
# functions, absurd options; each must give a clear message, a non-zero exit and no output.
# (tests/cli/hostile_input_test.py --known-failures runs the cases of bugs not fixed yet.)
if(TARGET hso-render AND Python3_Interpreter_FOUND)
  add_test(NAME cli_hostile_input
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_input_test.py $<TARGET_FILE:hso-render> -j 2)
endif()
