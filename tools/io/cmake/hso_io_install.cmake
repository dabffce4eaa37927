# cmake --install, the tools' part: hso-render, hso-info and hso-diff into bin/, hso_io.h,
# libhso_io.a (and libhso_io.so when built), their CMake targets hso::hso_io and
# hso::hso_io_shared (hso_ioTargets.cmake, which engine/cmake/hsoConfig.cmake.in includes when
# it is there: find_package(hso COMPONENTS io)) and a pkg-config file, hso_io.pc.
include(GNUInstallDirs)

install(TARGETS hso-render hso-info hso-diff RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

target_include_directories(hso_io PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# libhso_io.a is C++ inside. A C++ link pulls in its runtime; a C consumer's link (cc) does not,
# so the installed target names it, as hso names libm. (GCC's and, by default, clang's runtime.)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_link_libraries(hso_io INTERFACE $<INSTALL_INTERFACE:stdc++>)
endif()
set(_hso_io_install_targets hso_io)
if(TARGET hso_io_shared)
  target_include_directories(hso_io_shared PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  list(APPEND _hso_io_install_targets hso_io_shared)
endif()
install(TARGETS ${_hso_io_install_targets} EXPORT hso_ioTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/tools/include/hso/hso_io.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hso)
install(EXPORT hso_ioTargets NAMESPACE hso:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hso)

configure_file(${CMAKE_CURRENT_LIST_DIR}/hso_io.pc.in ${CMAKE_CURRENT_BINARY_DIR}/hso_io.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hso_io.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
