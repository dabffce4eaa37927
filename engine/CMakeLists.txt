# libhso.a: the engine. Files in src/ follow the pipeline: volume -> octree_build (C, H,
# templates) -> transfer_function (and segment_table, for pre-integration) -> distance_map ->
# camera/ray -> traverse_* (sources of runs) -> integrate, integrate_segments (the W-lane
# integrators) -> kernel_<level> (one per SIMD level) -> render (tiles on the job_system) -> api.
add_library(hso STATIC
  src/api.cpp
  src/camera.cpp
  src/distance_map.cpp
  src/engine_desc.cpp
  src/job_system.cpp
  src/kernel_scalar.cpp
  src/layout.cpp
  src/octree_build.cpp
  src/projection.cpp
  src/ray_bounds.cpp
  src/render.cpp
  src/segment_table.cpp
  src/simd_level.cpp
  src/transfer_function.cpp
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
# nothing may fuse.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(hso PRIVATE src/kernel_avx2.cpp src/kernel_avx512.cpp)
  set_source_files_properties(src/kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  set_source_files_properties(src/kernel_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512bw;-mavx512vl;-mavx512dq")
  target_compile_definitions(hso PRIVATE HSO_X86_KERNELS=1)
else()
  target_compile_definitions(hso PRIVATE HSO_X86_KERNELS=0)
endif()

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
