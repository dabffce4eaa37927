# libhso's tests (tests/CMakeLists.txt defines what they share).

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
  leaf_levels_test.cpp
  leap_margin_test.cpp
  octree_structure_test.cpp
  ray_setup_test.cpp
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

# The static library's size budget, per configuration (HSO_SIMD_LEVELS): the .text of the
# objects every build has (the scalar kernel and the rest of the engine) plus that of each SIMD
# kernel the build lists, each measured (g++ 12.2, Release, -O3) plus about 5%, so unintended
# growth fails in any configuration. History of the whole library's .text (all three levels):
# 402,138 at issue 9's SIMD kernels; 547,124 with pre-integration; 720,329 at 0.5.0 (float32
# voxels, MIP/MinIP, clipping); 789,579 with label maps; 830,168 with shading and blending lane
# by lane; 765,771 with runs sampled across rays (issue 25); 581,985 with shading, half-skewed
# and the leap rule read at run time and one scalar copy of the rare long-ray paths (issue 26);
# 533,728 with one integrator skeleton, MinIP as the MIP of negated samples and the rare voxel
# loads rolled; 497,284 with the traversal twins as one lane body and the scalar traversal's
# choices as flags; 411,013 with both, label maps one copy per level for every voxel type and
# the single-lane shading one scalar copy (issue 26, README "Library size"): the budgets below
# (sums: all three 411,013; -DHSO_SIMD_LEVELS=avx2 268,882; scalar only 137,394); 427,855 with
# pre-integration sampled across rays (issue 25; avx2 only 276,502, scalar only 135,235); 423,887
# with the child octant read beside the octant, the kernels without auto-vectorisation and the
# batches without the all-transparent test (avx2 only 276,162); 419,963 with the shading
# gradient's six samples from shared rows of voxels (avx512 145,000, avx2 137,513, scalar
# 52,221, the rest 85,229); 430,784 with the ray bounds in double lanes, pre-integration's own
# leaf bytes, octants without a transparent leaf added in one step and orthographic tiles sharing
# their direction (issue 25; avx512 147,854, avx2 141,521, scalar 53,046, the rest 88,363; avx2
# only 282,898), when the AVX2 budget was raised from 138,020 to 142,900, its measured size plus
# 1%. 433,700 with the C build's vectorised and branch-free loops (2.4x faster; the rest 88,363
# -> 91,267), when the common budget was raised from 144,340 to 146,000, its measured size plus
# 1.2%. Only the sums are enforced. Only Release builds without sanitizers are comparable.
set(hso_text_common 146000)    # measured 144,313: kernel_scalar.cpp.o 53,046, the rest 91,267 (137,466 at 411,013)
set(hso_text_avx2 142900)      # measured kernel_avx2.cpp.o 141,521 (131,448 at 411,013)
set(hso_text_avx512 149205)    # measured kernel_avx512.cpp.o 147,854 (142,099 at 411,013)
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
# (tests/engine/engine_layers_test.py reads every #include line; no build needed).
if(Python3_Interpreter_FOUND)
  add_test(NAME engine_layers
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/engine_layers_test.py ${PROJECT_SOURCE_DIR}/engine/src)
endif()

# The AVX code of libhso.a stays in its kernel objects (those HSO_SIMD_LEVELS lists, and only
# those): no AVX instruction elsewhere, no kernel function defined under a name another object
# defines (tests/engine/kernel_isolation.py). Like library_size, only Release builds without
# sanitizers (instrumented code adds its own symbols), and only on x86-64.
if(Python3_Interpreter_FOUND AND CMAKE_OBJDUMP AND CMAKE_NM AND HSO_SANITIZE STREQUAL ""
   AND CMAKE_BUILD_TYPE STREQUAL "Release" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  add_test(NAME kernel_isolation
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/kernel_isolation.py ${CMAKE_OBJDUMP} ${CMAKE_NM}
            $<TARGET_FILE:hso> ${HSO_BUILT_SIMD_LEVELS})
endif()

# The speed-constrained test (issue item 7): instruction counts of one small render under
# callgrind, per composited sample (none) and per ray (octree), at the scalar and AVX2 levels,
# against tests/engine/cost/budgets.txt. hso-cost-probe needs valgrind's callgrind.h; the test needs
# valgrind itself and skips (77) without it or without the dataset. Release builds without
# sanitizers only: the budgets were measured on one.
include(CheckIncludeFileCXX)
check_include_file_cxx(valgrind/callgrind.h HSO_HAVE_CALLGRIND_H)
if(HSO_HAVE_CALLGRIND_H)
  add_executable(hso-cost-probe cost/cost_probe.cpp)
  target_link_libraries(hso-cost-probe PRIVATE hso_tools_zlib)
  if(Python3_Interpreter_FOUND AND HSO_SANITIZE STREQUAL "" AND CMAKE_BUILD_TYPE STREQUAL "Release")
    add_test(NAME instruction_budget
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cost/instruction_budget.py
              --probe $<TARGET_FILE:hso-cost-probe> --data-dir ${HSO_DATA_DIR}
              --budgets ${CMAKE_CURRENT_SOURCE_DIR}/cost/budgets.txt)
    set_tests_properties(instruction_budget PROPERTIES SKIP_RETURN_CODE 77 LABELS "cost")
  endif()
endif()

# Hard cases for numerical stability (issue 5): every accelerator x leap x resume equals NONE
# bit for bit, with bounded work, on degenerate directions, geometry, volumes, data, transfer
# functions and steps. Public API only.
# Run once per SIMD level; at a level other than scalar each scene's unaccelerated image is also
# compared with a scalar engine's.
add_executable(hso_hard_cases_tests ${HSO_SIMD_MAIN}
  hard_cases/hard_case_scenes.cpp
  hard_cases/directions_test.cpp
  hard_cases/geometry_test.cpp
  hard_cases/sizes_test.cpp
  hard_cases/data_test.cpp
  hard_cases/projections_clipping_test.cpp
  hard_cases/orientation_test.cpp
  hard_cases/steps_transfer_functions_test.cpp
  hard_cases/tally_test.cpp)
target_link_libraries(hso_hard_cases_tests PRIVATE hso_test_support doctest::doctest)
hso_add_test_per_simd_level(hard_cases hso_hard_cases_tests)
