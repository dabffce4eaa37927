# HSO_BUILD_SHARED: also build libhso.so, for callers that load the library at run time (the
# ctypes binding in tools/python, other FFIs). libhso.a stays the library the project links.
# The shared target takes the static target's sources, include paths and compile options, so
# the two cannot drift apart, and exports only the public C API (hso_*) through a version
# script: the engine's C++ internals stay private.
option(HSO_BUILD_SHARED "Also build the shared library libhso.so" OFF)

if(HSO_BUILD_SHARED)
  get_target_property(_hso_sources hso SOURCES)
  get_target_property(_hso_includes hso INCLUDE_DIRECTORIES)
  get_target_property(_hso_options hso COMPILE_OPTIONS)
  get_target_property(_hso_definitions hso COMPILE_DEFINITIONS)
  add_library(hso_shared SHARED ${_hso_sources})
  add_library(hso::hso_shared ALIAS hso_shared)
  set_target_properties(hso_shared PROPERTIES
    OUTPUT_NAME hso
    EXPORT_NAME hso_shared
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(hso_shared PRIVATE ${_hso_includes})
  target_include_directories(hso_shared PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_compile_options(hso_shared PRIVATE ${_hso_options})
  target_compile_definitions(hso_shared PRIVATE ${_hso_definitions})
  target_link_libraries(hso_shared PRIVATE Threads::Threads m)
  target_link_options(hso_shared PRIVATE
    "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/cmake/hso_exports.map"
    "LINKER:--no-undefined")
  set_property(TARGET hso_shared APPEND PROPERTY LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cmake/hso_exports.map")
endif()
