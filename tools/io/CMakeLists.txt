# libhso_io.a: the C face (hso_io.cpp, header in tools/include/hso/hso_io.h) of the tools' file
# readers, presets and orbit camera. It is made of hso_io.cpp plus the very objects of
# hso_tools_core, hso_tools_zlib and hso_tools_oiio (tools/common/core, zlib and oiio), so an
# installed libhso_io.a needs nothing of the build tree and the readers exist once. Unlike libhso.a it allocates and needs zlib and OpenImageIO.
add_library(hso_io STATIC hso_io.cpp $<TARGET_OBJECTS:hso_tools_core> $<TARGET_OBJECTS:hso_tools_zlib>
            $<TARGET_OBJECTS:hso_tools_oiio>)
add_library(hso::hso_io ALIAS hso_io)
target_include_directories(hso_io
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/tools/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/tools)
# The objects above need what hso_tools_oiio needs; named here (not hso_tools_oiio itself, which
# is not installed) so the exported target carries them.
target_link_libraries(hso_io PUBLIC hso ZLIB::ZLIB PkgConfig::OIIO Threads::Threads)
add_dependencies(hso_io hso_tools_core hso_tools_zlib hso_tools_oiio)
# DICOM through the tools' GDCM helper, hso-dicom-reader, when this build has it: a process,
# not a library, so libhso_io links no GDCM.
if(TARGET hso-dicom-reader)
  set_property(SOURCE hso_io.cpp APPEND PROPERTY COMPILE_DEFINITIONS HSO_IO_DICOM=1)
endif()

# libhso_io.so (HSO_BUILD_SHARED), for Python's ctypes: the same objects, exporting only hso_io_*
# (the tools' C++ stays private). It links libhso.so rather than a copy of the engine, and finds
# it beside itself once installed (or in a wheel).
if(HSO_BUILD_SHARED)
  add_library(hso_io_shared SHARED hso_io.cpp $<TARGET_OBJECTS:hso_tools_core> $<TARGET_OBJECTS:hso_tools_zlib>
            $<TARGET_OBJECTS:hso_tools_oiio>)
  add_library(hso::hso_io_shared ALIAS hso_io_shared)
  set_target_properties(hso_io_shared PROPERTIES
    OUTPUT_NAME hso_io
    EXPORT_NAME hso_io_shared
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    INSTALL_RPATH "$ORIGIN")
  target_include_directories(hso_io_shared
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/tools/include>
    PRIVATE ${PROJECT_SOURCE_DIR}/tools)
  target_link_libraries(hso_io_shared PUBLIC hso_shared PRIVATE ZLIB::ZLIB PkgConfig::OIIO Threads::Threads)
  add_dependencies(hso_io_shared hso_tools_core hso_tools_zlib hso_tools_oiio)
  target_link_options(hso_io_shared PRIVATE
    "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/cmake/hso_io_exports.map"
    "LINKER:--no-undefined")
  set_property(TARGET hso_io_shared APPEND PROPERTY LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cmake/hso_io_exports.map")
endif()

include(cmake/hso_io_install.cmake)
