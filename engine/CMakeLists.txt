# libhso.a: the engine. Files in src/ follow the pipeline: volume -> octree_build (C, H,
# templates) -> transfer_function -> distance_map -> camera/ray -> traverse_* -> integrate ->
# render (tiles on the job_system) -> api.
add_library(hso STATIC
  src/api.cpp
  src/camera.cpp
  src/distance_map.cpp
  src/engine_desc.cpp
  src/job_system.cpp
  src/layout.cpp
  src/octree_build.cpp
  src/oracle.cpp
  src/render.cpp
  src/transfer_function.cpp
  $<TARGET_OBJECTS:hso_platform>)
add_library(hso::hso ALIAS hso)
target_include_directories(hso
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE src)
target_include_directories(hso PRIVATE ${PROJECT_SOURCE_DIR}/platform/include)
target_link_libraries(hso PUBLIC Threads::Threads)
# -ffp-contract=off: a fused multiply-add in one traversal and not in another would move a
# sample by an ulp and break the accelerated == unaccelerated identity.
# No exceptions or RTTI cross the C boundary.
target_compile_options(hso PRIVATE -ffp-contract=off -fno-exceptions -fno-rtti -fno-math-errno)

# Optional libhso.so (HSO_BUILD_SHARED) and the install rules (header, libraries, CMake
# package, pkg-config file); see engine/cmake/.
include(cmake/hso_shared_library.cmake)
include(cmake/hso_install.cmake)
