# The test suite, in three folders: engine/ (libhso: doctest suites on the public API and on its
# internals, a C99 test of the header, the size and instruction budgets), tools/ (the file
# readers, libhso_io, the command-line tools and hso-view) and bench/ (hso-bench's peers and
# report). Here: what they share (support/), the README's own tests and the Python binding's
# (python/, which CI's package step runs as it is), fuzz/ and package_consumer/ beside them.
find_package(doctest REQUIRED)
find_package(Python3 COMPONENTS Interpreter)
# Every suite includes what it shares by its path here ("support/data_skip.h").
include_directories(${CMAKE_CURRENT_SOURCE_DIR})

if(NOT TARGET hso_tools_zlib)
  message(FATAL_ERROR "the tests need zlib (for reading the shared datasets)")
endif()

add_library(hso_test_support STATIC support/test_support.cpp)
target_include_directories(hso_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hso_test_support PUBLIC hso hso_tools_zlib)
target_compile_definitions(hso_test_support PRIVATE HSO_DATA_DIR="${HSO_DATA_DIR}")

# Suites that create engines through test_support use support/simd_level_main.cpp: it reads
# HSO_TEST_SIMD (auto|scalar|avx2|avx512) and exits 77 ("skipped") when the CPU lacks the level.
# Every test of such a binary gets SKIP_RETURN_CODE 77.
set(HSO_SIMD_MAIN ${CMAKE_CURRENT_SOURCE_DIR}/support/simd_level_main.cpp)
# The other suites' main: like that one, it exits 77 when a case skipped for want of its data
# (support/data_skip.h) and nothing failed.
set(HSO_DOCTEST_MAIN ${CMAKE_CURRENT_SOURCE_DIR}/support/doctest_main.cpp)
set(HSO_TEST_SIMD_LEVELS scalar avx2 avx512)
# Levels whose per-level suites run the reduced scene sweep (HSO_TEST_SCOPE=reduced,
# support/test_support.h): CI's sanitizer builds name the levels below the widest (.ci/run).
set(HSO_TEST_REDUCED_LEVELS "" CACHE STRING "SIMD levels (scalar;avx2;avx512) whose suites sweep fewer scenes")

# Registers NAME.LEVEL for every level, each running TARGET with HSO_TEST_SIMD=LEVEL, so the
# suite runs once per SIMD level (api.scalar, api.avx2, api.avx512). LABELS go on each.
function(hso_add_test_per_simd_level name target)
  cmake_parse_arguments(arg "" "" "LABELS" ${ARGN})
  foreach(level IN LISTS HSO_TEST_SIMD_LEVELS)
    add_test(NAME ${name}.${level} COMMAND ${target})
    set(scope full)
    if(level IN_LIST HSO_TEST_REDUCED_LEVELS)
      set(scope reduced)
    endif()
    set_tests_properties(${name}.${level} PROPERTIES ENVIRONMENT "HSO_TEST_SIMD=${level};HSO_TEST_SCOPE=${scope}"
      SKIP_RETURN_CODE 77)
    if(arg_LABELS)
      set_tests_properties(${name}.${level} PROPERTIES LABELS "${arg_LABELS}")
    endif()
  endforeach()
endfunction()

add_subdirectory(engine)
add_subdirectory(tools)
add_subdirectory(bench)

# The README's C quick start, compiled as written by the C compiler (-std=c99 -pedantic -Werror)
# with the README's link line, and run. Not under sanitizers: libhso.a is then instrumented and
# a plain cc link line cannot link it.
if(HSO_SANITIZE STREQUAL "")
  add_test(NAME readme_quick_start
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_quick_start.sh ${CMAKE_C_COMPILER} ${PROJECT_SOURCE_DIR}/README.md
            ${PROJECT_SOURCE_DIR}/engine/include $<TARGET_FILE:hso> ${CMAKE_CURRENT_BINARY_DIR}/readme_quick_start)
endif()

# Every shell, CMake and Python block of README.md, run as written (tests/readme_blocks_test.py;
# the comment above a block says how, or why not). The Python blocks install the package into a
# venv from this build tree's libraries, so they need HSO_BUILD_SHARED (label python: CI's Python
# step runs them). Not under sanitizers: the blocks run the tools and libraries as users would.
find_package(Python3 COMPONENTS Interpreter)
if(HSO_SANITIZE STREQUAL "" AND Python3_Interpreter_FOUND AND TARGET hso-render)
  add_test(NAME readme_blocks
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/readme_blocks_test.py ${PROJECT_SOURCE_DIR}
            ${PROJECT_BINARY_DIR} ${HSO_DATA_DIR})
  set_tests_properties(readme_blocks PROPERTIES TIMEOUT 1500)
  if(TARGET hso_shared AND TARGET hso_io_shared)
    add_test(NAME readme_python
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/readme_blocks_test.py ${PROJECT_SOURCE_DIR}
              ${PROJECT_BINARY_DIR} ${HSO_DATA_DIR} --kind python)
    set_tests_properties(readme_python PROPERTIES LABELS "python" TIMEOUT 1500)
  endif()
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
  # NumPy first (issue 12): dims, dtype and strides from the array, refusals; skips without NumPy.
  add_test(NAME python_numpy
    COMMAND ${CMAKE_COMMAND} -E env HSO_LIBRARY=$<TARGET_FILE:hso_shared>
            ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_numpy.py $<TARGET_FILE:hso_python_reference>)
  set_tests_properties(python_binding python_numpy PROPERTIES LABELS "python")
endif()
# hso.io (libhso_io.so) against io_reference, a C99 program on libhso_io.a and libhso.a.
if(TARGET hso_shared AND TARGET hso_io_shared AND Python3_Interpreter_FOUND AND HSO_SANITIZE STREQUAL "")
  # DICOM goes through the tools' helper, which neither test program has beside it here.
  set(python_io_dicom_reader "")
  if(TARGET hso-dicom-reader)
    set(python_io_dicom_reader HSO_DICOM_READER=$<TARGET_FILE:hso-dicom-reader>)
  endif()
  add_executable(hso_io_reference python/io_reference.c)
  set_target_properties(hso_io_reference PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(hso_io_reference PRIVATE -std=c99 -pedantic)
  target_link_libraries(hso_io_reference PRIVATE hso_io)
  add_test(NAME python_io
    COMMAND ${CMAKE_COMMAND} -E env HSO_LIBRARY=$<TARGET_FILE:hso_shared> HSO_IO_LIBRARY=$<TARGET_FILE:hso_io_shared>
            ${python_io_dicom_reader}
            ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_io.py $<TARGET_FILE:hso_io_reference> ${HSO_DATA_DIR})
  add_test(NAME python_bricks
    COMMAND ${CMAKE_COMMAND} -E env HSO_LIBRARY=$<TARGET_FILE:hso_shared> HSO_IO_LIBRARY=$<TARGET_FILE:hso_io_shared>
            ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_bricks.py)
  set_tests_properties(python_io python_bricks PROPERTIES LABELS "python")
  set_tests_properties(python_io PROPERTIES SKIP_RETURN_CODE 77)  # without the shared datasets
  # hso.render and oriented volumes from Python against hso-render's PNGs (hso-diff).
  if(TARGET hso-render AND TARGET hso-diff)
    add_test(NAME python_render
      COMMAND ${CMAKE_COMMAND} -E env HSO_LIBRARY=$<TARGET_FILE:hso_shared> HSO_IO_LIBRARY=$<TARGET_FILE:hso_io_shared>
              ${python_io_dicom_reader}
              ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_render.py $<TARGET_FILE:hso-render>
              $<TARGET_FILE:hso-diff> ${HSO_DATA_DIR})
    set_tests_properties(python_render PROPERTIES LABELS "python" SKIP_RETURN_CODE 77)
  endif()
endif()
