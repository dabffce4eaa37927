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

# Suites that create engines through test_support use support/simd_level_main.cpp: it reads
# HSO_TEST_SIMD (auto|scalar|avx2|avx512) and exits 77 ("skipped") when the CPU lacks the level.
# Every test of such a binary gets SKIP_RETURN_CODE 77.
set(HSO_SIMD_MAIN ${CMAKE_CURRENT_SOURCE_DIR}/support/simd_level_main.cpp)
set(HSO_TEST_SIMD_LEVELS scalar avx2 avx512)

# Registers NAME.LEVEL for every level, each running TARGET with HSO_TEST_SIMD=LEVEL, so the
# suite runs once per SIMD level (api.scalar, api.avx2, api.avx512). LABELS go on each.
function(hso_add_test_per_simd_level name target)
  cmake_parse_arguments(arg "" "" "LABELS" ${ARGN})
  foreach(level IN LISTS HSO_TEST_SIMD_LEVELS)
    add_test(NAME ${name}.${level} COMMAND ${target})
    set_tests_properties(${name}.${level} PROPERTIES ENVIRONMENT "HSO_TEST_SIMD=${level}" SKIP_RETURN_CODE 77)
    if(arg_LABELS)
      set_tests_properties(${name}.${level} PROPERTIES LABELS "${arg_LABELS}")
    endif()
  endforeach()
endfunction()

# Suites that see only the public API: identity, determinism, misuse, memory, analytic.
add_executable(hso_api_tests
  ${HSO_SIMD_MAIN}
  accel_identity_test.cpp
  analytic_test.cpp
  api_misuse_test.cpp
  buffer_overlap_test.cpp
  determinism_test.cpp
  engine_memory_test.cpp
  label_maps_test.cpp
  preintegration_test.cpp
  projections_test.cpp
  clipping_test.cpp
  orientation_test.cpp
  bricks_test.cpp
  render_stop_test.cpp)
target_link_libraries(hso_api_tests PRIVATE hso_test_support doctest::doctest)
hso_add_test_per_simd_level(api hso_api_tests LABELS threads)

# Every SIMD level against the scalar one, bit for bit and counter for counter (it loops over
# the levels itself, so it runs once), and no level reading outside the voxel array (guard
# pages). Public API only.
add_executable(hso_simd_levels_tests ${HSO_SIMD_MAIN} simd_levels_test.cpp)
target_link_libraries(hso_simd_levels_tests PRIVATE hso_test_support doctest::doctest)
add_test(NAME simd_levels COMMAND hso_simd_levels_tests)
set_tests_properties(simd_levels PROPERTIES SKIP_RETURN_CODE 77)
add_executable(hso_voxel_bounds_tests ${HSO_SIMD_MAIN} voxel_bounds_test.cpp)
target_link_libraries(hso_voxel_bounds_tests PRIVATE hso_test_support doctest::doctest)
add_test(NAME voxel_bounds COMMAND hso_voxel_bounds_tests)
set_tests_properties(voxel_bounds PROPERTIES SKIP_RETURN_CODE 77)

# Suites that check the engine's internal structures against brute force.
add_executable(hso_internal_tests
  ${HSO_SIMD_MAIN}
  distance_map_test.cpp
  leap_margin_test.cpp
  octree_structure_test.cpp
  traversal_counting_test.cpp)
target_include_directories(hso_internal_tests PRIVATE ${PROJECT_SOURCE_DIR}/engine/src ${PROJECT_SOURCE_DIR}/platform/include)
target_link_libraries(hso_internal_tests PRIVATE hso_test_support doctest::doctest)
add_test(NAME internal COMMAND hso_internal_tests)
set_tests_properties(internal PROPERTIES SKIP_RETURN_CODE 77)

# The C99 compile-and-run test of hso.h.
add_executable(hso_c_api_test c_api_test.c)
set_target_properties(hso_c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(hso_c_api_test PRIVATE -std=c99 -pedantic -Wall -Wextra -Werror)
target_link_libraries(hso_c_api_test PRIVATE hso)
add_test(NAME c_api COMMAND hso_c_api_test)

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

# The allocation counter replaces malloc, which sanitizers must own.
if(HSO_SANITIZE STREQUAL "")
  add_executable(hso_no_allocation_test ${HSO_SIMD_MAIN} no_allocation_test.cpp)
  target_link_libraries(hso_no_allocation_test PRIVATE hso_test_support doctest::doctest)
  add_test(NAME no_allocation COMMAND hso_no_allocation_test)
  set_tests_properties(no_allocation PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The benchmark's oracle (the hso_oracle library, engine/oracle/): this suite sees its header,
# the others only the public one.
add_executable(hso_oracle_tests ${HSO_SIMD_MAIN} oracle_test.cpp)
target_link_libraries(hso_oracle_tests PRIVATE hso_test_support hso_oracle doctest::doctest)
hso_add_test_per_simd_level(oracle hso_oracle_tests LABELS threads)

# Volume file formats (NRRD, MetaImage, NIfTI-1): well-formed and malformed headers.
add_library(hso_format_fixtures STATIC formats/format_fixtures.cpp)
target_include_directories(hso_format_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hso_format_fixtures PUBLIC ZLIB::ZLIB)
add_executable(hso_formats_tests doctest_main.cpp formats_test.cpp anatomical_views_test.cpp reader_limits_test.cpp transfer_function_fit_test.cpp
  volume_box_test.cpp brick_layout_test.cpp work_cut_test.cpp)
target_link_libraries(hso_formats_tests PRIVATE hso_tools_io hso_format_fixtures doctest::doctest)
# volume_box_test.cpp compares a box of a shared dataset with the whole read (skipped without it).
target_compile_definitions(hso_formats_tests PRIVATE HSO_DATA_DIR="${HSO_DATA_DIR}")
add_test(NAME formats COMMAND hso_formats_tests)

if(TARGET hso_tools_image)
  # Slice stacks go through OpenImageIO.
  add_executable(hso_slice_stack_tests doctest_main.cpp slice_stack_test.cpp)
  target_link_libraries(hso_slice_stack_tests PRIVATE hso_tools_image hso_format_fixtures doctest::doctest)
  add_test(NAME slice_stacks COMMAND hso_slice_stack_tests)
endif()

# DICOM series (GDCM): fixtures written by the test with GDCM, then read back voxel for voxel;
# the last case runs hso-info and hso-render on them.
# The reader runs GDCM in hso-dicom-reader (tools/common/formats/dicom_child.h), which a program
# finds next to itself; the test executable lives in tests/, not tools/, so it is told the
# helper's path in HSO_DICOM_READER (the generator expression names the file this build made,
# whatever the build directory or generator; a compile definition would also be baked into a
# binary that outlives the build tree). hso-info and hso-render find theirs beside them.
# The test starts a helper per load (about a hundred): TIMEOUT makes a hang fail the test
# instead of using up the CI job (10-15 s Release, 16-43 s ASan, on two cores).
if(TARGET hso_tools_dicom AND TARGET hso-render AND TARGET hso-dicom-reader)
  add_executable(hso_dicom_tests doctest_main.cpp dicom_test.cpp)
  target_link_libraries(hso_dicom_tests PRIVATE hso_tools_dicom hso_tools_image hso_format_fixtures gdcmMSFF doctest::doctest)
  add_dependencies(hso_dicom_tests hso-dicom-reader)
  add_test(NAME dicom COMMAND ${CMAKE_COMMAND} -E env HSO_INFO=$<TARGET_FILE:hso-info> HSO_RENDER=$<TARGET_FILE:hso-render>
           HSO_DICOM_READER=$<TARGET_FILE:hso-dicom-reader> $<TARGET_FILE:hso_dicom_tests>)
  set_tests_properties(dicom PROPERTIES TIMEOUT 600)
endif()

# libhso_io (tools/include/hso/hso_io.h) against the tools it wraps: readers, messages, presets,
# transfer-function tables, the orbit camera, and a render equal to hso-render's PNG.
if(TARGET hso_io AND TARGET hso-render)
  add_executable(hso_io_tests doctest_main.cpp io/hso_io_test.cpp)
  target_link_libraries(hso_io_tests PRIVATE hso_io hso_tools_image hso_format_fixtures doctest::doctest)
  add_test(NAME io_library COMMAND ${CMAKE_COMMAND} -E env HSO_RENDER=$<TARGET_FILE:hso-render> $<TARGET_FILE:hso_io_tests>)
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
  # hso.render and oriented volumes from Python against hso-render's PNGs (hso-diff).
  if(TARGET hso-render AND TARGET hso-diff)
    add_test(NAME python_render
      COMMAND ${CMAKE_COMMAND} -E env HSO_LIBRARY=$<TARGET_FILE:hso_shared> HSO_IO_LIBRARY=$<TARGET_FILE:hso_io_shared>
              ${python_io_dicom_reader}
              ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_render.py $<TARGET_FILE:hso-render>
              $<TARGET_FILE:hso-diff> ${HSO_DATA_DIR})
    set_tests_properties(python_render PROPERTIES LABELS "python")
  endif()
endif()

# The static library's size budget, per configuration (HSO_SIMD_LEVELS): the .text of the
# objects every build has (the scalar kernel and the rest of the engine) plus that of each SIMD
# kernel the build lists, each measured (g++ 12.2, Release, -O3) plus about 5%, so unintended
# growth fails in any configuration. History of the whole library's .text (all three levels):
# 402,138 at issue 9's SIMD kernels; 547,124 with pre-integration; 720,329 at 0.5.0 (float32
# voxels, MIP/MinIP, clipping); 789,579 with label maps; 830,168 with shading and blending lane
# by lane; 765,771 with runs sampled across rays (issue 25); 581,985 with shading, half-skewed
# and the leap rule read at run time and one scalar copy of the rare long-ray paths (issue 26,
# README "Library size"): the figures below (sums: all three 581,985; -DHSO_SIMD_LEVELS=avx2
# 383,297; scalar only 203,341). Only Release builds without sanitizers are comparable.
set(hso_text_common 213575)    # measured 203,405: kernel_scalar.cpp.o 66,330, the rest 137,075
set(hso_text_avx2 188920)      # measured kernel_avx2.cpp.o 179,924
set(hso_text_avx512 208589)    # measured kernel_avx512.cpp.o 198,656
set(hso_text_budget ${hso_text_common})
foreach(level IN LISTS HSO_BUILT_SIMD_LEVELS)
  math(EXPR hso_text_budget "${hso_text_budget} + ${hso_text_${level}}")
endforeach()
list(JOIN HSO_BUILT_SIMD_LEVELS " " hso_built_levels)
find_program(HSO_SIZE_TOOL NAMES size)
if(HSO_SIZE_TOOL AND HSO_SANITIZE STREQUAL "" AND CMAKE_BUILD_TYPE STREQUAL "Release")
  add_test(NAME library_size
    COMMAND ${CMAKE_COMMAND} -DSIZE=${HSO_SIZE_TOOL} -DLIBRARY=$<TARGET_FILE:hso> -DBUDGET=${hso_text_budget}
            "-DLEVELS=scalar ${hso_built_levels}" -P ${CMAKE_CURRENT_SOURCE_DIR}/size_budget.cmake)
endif()

# engine/src's folders by stage: each includes only itself and the stages below it
# (tests/engine_layers_test.py reads every #include line; no build needed).
if(Python3_Interpreter_FOUND)
  add_test(NAME engine_layers
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/engine_layers_test.py ${PROJECT_SOURCE_DIR}/engine/src)
endif()

# The AVX code of libhso.a stays in its kernel objects (those HSO_SIMD_LEVELS lists, and only
# those): no AVX instruction elsewhere, no kernel function defined under a name another object
# defines (tests/kernel_isolation.py). Like library_size, only Release builds without
# sanitizers (instrumented code adds its own symbols), and only on x86-64.
if(Python3_Interpreter_FOUND AND CMAKE_OBJDUMP AND CMAKE_NM AND HSO_SANITIZE STREQUAL ""
   AND CMAKE_BUILD_TYPE STREQUAL "Release" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  add_test(NAME kernel_isolation
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/kernel_isolation.py ${CMAKE_OBJDUMP} ${CMAKE_NM}
            $<TARGET_FILE:hso> ${HSO_BUILT_SIMD_LEVELS})
endif()

# The speed-constrained test (issue item 7): instruction counts of one small render under
# callgrind, per composited sample (none) and per ray (octree), at the scalar and AVX2 levels,
# against tests/cost/budgets.txt. hso-cost-probe needs valgrind's callgrind.h; the test needs
# valgrind itself and skips (77) without it or without the dataset. Release builds without
# sanitizers only: the budgets were measured on one.
include(CheckIncludeFileCXX)
check_include_file_cxx(valgrind/callgrind.h HSO_HAVE_CALLGRIND_H)
if(HSO_HAVE_CALLGRIND_H)
  add_executable(hso-cost-probe cost/cost_probe.cpp)
  target_link_libraries(hso-cost-probe PRIVATE hso_tools_io)
  if(Python3_Interpreter_FOUND AND HSO_SANITIZE STREQUAL "" AND CMAKE_BUILD_TYPE STREQUAL "Release")
    add_test(NAME instruction_budget
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cost/instruction_budget.py
              --probe $<TARGET_FILE:hso-cost-probe> --data-dir ${HSO_DATA_DIR}
              --budgets ${CMAKE_CURRENT_SOURCE_DIR}/cost/budgets.txt)
    set_tests_properties(instruction_budget PROPERTIES SKIP_RETURN_CODE 77 LABELS "cost")
  endif()
endif()

# The command-line tools: hso-info, hso-render --turntable, hso-diff, slice stacks.
if(TARGET hso-render AND TARGET hso-info AND TARGET hso-diff AND Python3_Interpreter_FOUND)
  add_test(NAME tools_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli_test.sh $<TARGET_FILE_DIR:hso-render>)
  # hso-render --max-memory / --bricks against the whole render (NumPy writes the volumes).
  add_test(NAME render_bricks COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/render_bricks_test.py
           $<TARGET_FILE_DIR:hso-render> ${HSO_DATA_DIR})
  set_tests_properties(render_bricks PROPERTIES SKIP_RETURN_CODE 77)
endif()

# Hard cases for numerical stability (issue 5): every accelerator x leap x resume equals NONE
# bit for bit, with bounded work, on degenerate directions, geometry, volumes, data, transfer
# functions and steps. Public API only.
# Run once per SIMD level; at a level other than scalar each scene's unaccelerated image is also
# compared with a scalar engine's.
add_executable(hso_hard_cases_tests ${HSO_SIMD_MAIN} hard_cases_test.cpp)
target_link_libraries(hso_hard_cases_tests PRIVATE hso_test_support doctest::doctest)
hso_add_test_per_simd_level(hard_cases hso_hard_cases_tests)

# Hostile input for hso-render (issue 5): corrupt, truncated and lying files, bad transfer
# functions, absurd options; each must give a clear message, a non-zero exit and no output.
# (tests/cli/hostile_input_test.py --known-failures runs the cases of bugs not fixed yet.)
if(TARGET hso-render AND Python3_Interpreter_FOUND)
  add_test(NAME cli_hostile_input
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_input_test.py $<TARGET_FILE:hso-render> -j 2)
endif()

# Write safety (issue 14): failed writes (ulimit -f) keep the old file and leave no temporary,
# planted symlinks are never written through, bad outputs fail before the render, hso-diff
# refuses lying image headers before allocating, --json stays valid JSON for any file name.
if(TARGET hso-render AND TARGET hso-diff AND Python3_Interpreter_FOUND)
  add_test(NAME cli_write_safety
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/write_safety_test.py $<TARGET_FILE:hso-render>
                   $<TARGET_FILE:hso-diff> -j 2)
endif()

# hso-view (issue 13): its HTTP side (token, assets, frames equal to hso-render's files, bad
# requests, a newer frame cancelling the one in flight, shutdown), what the page's controls ask
# of it (issue 29: modes, views, clipping, slices, label maps, presets), then the page in
# headless chromium through Selenium (skips without chromium, chromedriver or python3-selenium).
# Debian's python3 is the one python3-selenium installs into.
if(TARGET hso-view AND TARGET hso-render AND Python3_Interpreter_FOUND)
  set(view_python ${Python3_EXECUTABLE})
  if(EXISTS /usr/bin/python3)
    set(view_python /usr/bin/python3)
  endif()
  add_test(NAME view_api COMMAND ${view_python} ${CMAKE_CURRENT_SOURCE_DIR}/view/view_api_test.py
                                 $<TARGET_FILE:hso-view> $<TARGET_FILE:hso-render> ${HSO_DATA_DIR})
  add_test(NAME view_features COMMAND ${view_python} ${CMAKE_CURRENT_SOURCE_DIR}/view/view_features_test.py
                                      $<TARGET_FILE:hso-view> $<TARGET_FILE:hso-render> ${HSO_DATA_DIR})
  add_test(NAME view_browser COMMAND ${view_python} ${CMAKE_CURRENT_SOURCE_DIR}/view/view_browser_test.py
                                     $<TARGET_FILE:hso-view> $<TARGET_FILE:hso-render> ${HSO_DATA_DIR})
  # Issue 27: hostile connections, headers and bodies, over raw sockets (view_load.py measures
  # the same under load; it times things, so it is not a test).
  add_test(NAME view_limits COMMAND ${view_python} ${CMAKE_CURRENT_SOURCE_DIR}/view/view_limits_test.py
                                    $<TARGET_FILE:hso-view> ${HSO_DATA_DIR})
  set_tests_properties(view_api view_features view_browser view_limits PROPERTIES SKIP_RETURN_CODE 77 LABELS "view")
endif()

# The other tests that start tool processes (hso-render, hso-info, hso-view, some reading DICOM
# through hso-dicom-reader): a hang in a child fails the test instead of using up the CI job.
# 1500 s is CTest's own default when include(CTest) sets one (enable_testing() alone sets
# none): about ten times the slowest of them, cli_hostile_input (70 s Release, 140 s ASan, with
# ctest -j2 on two cores).
foreach(spawning_test io_library tools_cli cli_hostile_input cli_write_safety view_api view_features view_browser view_limits)
  if(TEST ${spawning_test})
    set_tests_properties(${spawning_test} PROPERTIES TIMEOUT 1500)
  endif()
endforeach()

# hso-bench's VTK peer: the scene its driver is told (camera, spacing, control points) is
# hso-render's. Pure translation, no VTK and no timing, so it runs everywhere.
add_executable(hso_peer_scene_tests doctest_main.cpp peer_scene_test.cpp
  ${PROJECT_SOURCE_DIR}/tools/hso_bench/peer_scene.cpp ${PROJECT_SOURCE_DIR}/tools/hso_bench/scene.cpp)
target_include_directories(hso_peer_scene_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(hso_peer_scene_tests PRIVATE hso_tools_io doctest::doctest)
add_test(NAME peer_scene COMMAND hso_peer_scene_tests)

# hso-bench's VolPack peer (built where libvolpack1-dev is): its image of a small generated
# volume against hso's, and against hso's shifted half a pixel and seen from behind (which must
# differ more), so a wrong half-pixel offset or depth sign in the driver fails. A few seconds.
if(TARGET hso-volpack-peer)
  add_executable(hso_volpack_peer_tests doctest_main.cpp volpack_peer_test.cpp
    ${PROJECT_SOURCE_DIR}/tools/hso_bench/volpack_driver.cpp ${PROJECT_SOURCE_DIR}/tools/hso_bench/peer_process.cpp
    ${PROJECT_SOURCE_DIR}/tools/hso_bench/child_process.cpp ${PROJECT_SOURCE_DIR}/tools/hso_bench/scene.cpp)
  target_include_directories(hso_volpack_peer_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools)
  target_link_libraries(hso_volpack_peer_tests PRIVATE hso_tools_io doctest::doctest)
  add_test(NAME volpack_peer COMMAND hso_volpack_peer_tests)
  set_tests_properties(volpack_peer PROPERTIES TIMEOUT 300
                       ENVIRONMENT "HSO_VOLPACK_PEER=$<TARGET_FILE:hso-volpack-peer>")
endif()

# hso-bench's knobs section: the log-linear interpolation of a plain step front (no timing).
add_executable(hso_knob_front_tests doctest_main.cpp knob_front_test.cpp
  ${PROJECT_SOURCE_DIR}/tools/hso_bench/knob_front.cpp)
target_include_directories(hso_knob_front_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(hso_knob_front_tests PRIVATE doctest::doctest)
add_test(NAME knob_front COMMAND hso_knob_front_tests)

# hso-bench's report opens with the frame times (issue 28): the section's structure on hydrogen.
if(TARGET hso-bench)
  add_test(NAME bench_frames COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/bench_frames_test.sh
           $<TARGET_FILE:hso-bench> ${HSO_DATA_DIR})
  set_tests_properties(bench_frames PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# hso-render-mpi (HSO_BUILD_MPI): mpirun -np 4 against hso-render on a shared dataset.
if(TARGET hso-render-mpi)
  add_test(NAME render_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/render_mpi_test.sh
           $<TARGET_FILE_DIR:hso-render> ${HSO_DATA_DIR} ${MPIEXEC_EXECUTABLE})
  set_tests_properties(render_mpi PROPERTIES LABELS mpi TIMEOUT 900)
endif()
