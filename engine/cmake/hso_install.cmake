# cmake --install: the header, libhso.a (and libhso.so when HSO_BUILD_SHARED is on), a CMake
# package (find_package(hso) gives hso::hso, the static library, and hso::hso_shared when it
# was built) and a pkg-config file, hso.pc. Both package files locate the prefix from where
# they are installed, so `cmake --install build --prefix DIR` works for any DIR.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

target_include_directories(hso PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The engine calls libm (expm1, log1p, tan). A C++ link pulls it in through libstdc++; a C
# consumer's link does not, so the installed target names it.
target_link_libraries(hso INTERFACE $<INSTALL_INTERFACE:m>)
set(_hso_install_targets hso)
if(TARGET hso_shared)
  target_include_directories(hso_shared PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  list(APPEND _hso_install_targets hso_shared)
endif()

install(TARGETS ${_hso_install_targets} EXPORT hsoTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/include/hso/hso.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hso)

set(HSO_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hso)
install(EXPORT hsoTargets NAMESPACE hso:: DESTINATION ${HSO_CMAKE_INSTALL_DIR})
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/hsoConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hsoConfig.cmake
  INSTALL_DESTINATION ${HSO_CMAKE_INSTALL_DIR})
# 0.x releases may break the API between minor versions, so only the same minor is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hsoConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hsoConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/hsoConfigVersion.cmake
  DESTINATION ${HSO_CMAKE_INSTALL_DIR})

configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/hso.pc.in ${CMAKE_CURRENT_BINARY_DIR}/hso.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hso.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
