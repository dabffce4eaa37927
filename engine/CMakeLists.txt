# libhso.a: the engine. src/ is in folders by stage, each including only folders below it
# (tests/engine/engine_layers_test.py checks the #include lines):
#   base -> octree -> classify -> setup -> arena -> build -> traverse -> integrate -> kernel ->
#   render -> api
# base: types every stage uses; octree, classify: the structures and the transfer function's
# lookups; setup: the camera, rays and the render set-up the kernels read (and their function
# types); arena: the engine object in the caller's block and the job system; build: what writes
# the block (octrees, distance map, tables); traverse: sources of runs; integrate: the W-lane
# integrators; kernel: the only folder compiled per instruction set; render: tiles on the jobs;
# api: hso.h's functions.
add_library(hso STATIC
  src/classify/projection.cpp
  src/setup/camera.cpp
  src/arena/job_system.cpp
  src/arena/plan_layout.cpp
  src/build/bin_ranges.cpp
  src/build/leaf_levels.cpp
  src/build/distance_map.cpp
  src/build/octree_build.cpp
  src/build/segment_table.cpp
  src/build/transfer_function.cpp
  src/kernel/kernel_scalar.cpp
  src/kernel/simd_level.cpp
  src/render/extreme_setup.cpp
  src/render/ray_bounds_build.cpp
  src/render/render.cpp
  src/render/render_plan.cpp
  src/api/api.cpp
  src/api/engine_desc.cpp
  $<TARGET_OBJECTS:hso_platform>)
add_library(hso::hso ALIAS hso)
target_include_directories(hso
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE src)
target_include_directories(hso PRIVATE ${PROJECT_SOURCE_DIR}/platform/include)
target_link_libraries(hso PUBLIC Threads::Threads)
# -ffp-contract=off: a fused multiply-add in one traversal, kernel or SIMD level and not in
# another would move a sample by an ulp and break the identity of images.
# No exceptions or RTTI cross the C boundary.
target_compile_options(hso PRIVATE -ffp-contract=off -fno-exceptions -fno-rtti -fno-math-errno)

# The SIMD kernels: each file alone is compiled for its instruction set, never -march=native, so
# the library runs on any x86-64 and picks a kernel from CPUID at engine creation. No -mfma:
# nothing may fuse. No auto-vectorisation: the kernels' lanes are written out, and the
# vectoriser only added versions of their lane-by-lane loops (5.5 KB of .text; the 32 benchmark
# scenes rendered 0.8% faster without them: docs/DESIGN.md, "Runs, one integrator").
# HSO_SIMD_LEVELS lists the ones to build (as Embree's EMBREE_ISA_* options do): an embedded
# build keeps one kernel, or none but the scalar one, which is always built. A level left out
# is refused as one the CPU lacks (simd_level.cpp).
set(HSO_SIMD_LEVELS "avx2;avx512" CACHE STRING
    "SIMD kernels built besides the scalar one: a list of avx2, avx512 (may be empty; x86-64 only)")
set(hso_kernel_flags_avx2 "-mavx2;-fno-tree-vectorize")
set(hso_kernel_flags_avx512 "-mavx512f;-mavx512bw;-mavx512vl;-mavx512dq;-fno-tree-vectorize")
set(built "")
foreach(level IN LISTS HSO_SIMD_LEVELS)
  if(NOT level MATCHES "^(avx2|avx512)$")
    message(FATAL_ERROR "HSO_SIMD_LEVELS: unknown level '${level}' (expected a list of avx2, avx512)")
  endif()
  if(NOT level IN_LIST built)
    list(APPEND built ${level})
  endif()
endforeach()
if(built AND NOT CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  message(STATUS "hso: ${CMAKE_SYSTEM_PROCESSOR} has no x86 SIMD kernels; only the scalar one is built")
  set(built "")
endif()
foreach(level avx2 avx512)
  string(TOUPPER ${level} LEVEL)
  if(level IN_LIST built)
    target_sources(hso PRIVATE src/kernel/kernel_${level}.cpp)
    set_source_files_properties(src/kernel/kernel_${level}.cpp PROPERTIES COMPILE_OPTIONS "${hso_kernel_flags_${level}}")
    target_compile_definitions(hso PRIVATE HSO_KERNEL_${LEVEL}=1)
  else()
    target_compile_definitions(hso PRIVATE HSO_KERNEL_${LEVEL}=0)
  endif()
endforeach()
set(HSO_BUILT_SIMD_LEVELS "${built}" CACHE INTERNAL "The SIMD kernels this build compiles (HSO_SIMD_LEVELS, checked)")
message(STATUS "hso: SIMD kernels: scalar ${built}")

# BENCHMARK-ONLY: the oracle (oracle/oracle.h), on the engine's internals. hso-bench and the
# oracle tests link it; it is not part of libhso.a and is not installed.
add_library(hso_oracle STATIC oracle/oracle.cpp)
target_include_directories(hso_oracle PUBLIC oracle src ${PROJECT_SOURCE_DIR}/platform/include)
target_link_libraries(hso_oracle PUBLIC hso)
target_compile_options(hso_oracle PRIVATE -ffp-contract=off -fno-exceptions -fno-rtti -fno-math-errno)

# Optional libhso.so (HSO_BUILD_SHARED) and the install rules (header, libraries, CMake
# package, pkg-config file); see engine/cmake/.
include(cmake/hso_shared_library.cmake)
include(cmake/hso_install.cmake)
