cmake_minimum_required(VERSION 3.25)
project(hso VERSION 0.6.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HSO_WERROR "Treat warnings as errors" OFF)
option(HSO_BUILD_TESTS "Build the test suite" ON)
option(HSO_BUILD_BENCH "Build hso-bench and hso-policy-study (measurement tools; the bench_frames test checks the report's first table)" ON)
option(HSO_BUILD_MPI "Build hso-render-mpi (needs MPI and IceT; see tools/hso_render_mpi)" OFF)
set(HSO_SANITIZE "" CACHE STRING "Sanitizer build: '', 'address' (ASan+UBSan) or 'thread' (TSan)")

add_compile_options(-Wall -Wextra)
if(HSO_WERROR)
  add_compile_options(-Werror)
endif()
if(HSO_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(HSO_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT HSO_SANITIZE STREQUAL "")
  message(FATAL_ERROR "HSO_SANITIZE must be '', 'address' or 'thread'")
endif()

# libFuzzer targets (tests/fuzz): clang only; everything is built with coverage for the fuzzer
# and ASan+UBSan, so HSO_SANITIZE must stay empty.
option(HSO_FUZZ "Build the libFuzzer targets (clang; implies ASan+UBSan)" OFF)
if(HSO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HSO_FUZZ needs clang (CC=clang CXX=clang++)")
  endif()
  if(NOT HSO_SANITIZE STREQUAL "")
    message(FATAL_ERROR "HSO_FUZZ brings its own sanitizers; leave HSO_SANITIZE empty")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)

add_subdirectory(platform)
add_subdirectory(engine)

# The tools are the only code that uses OpenImageIO (and zlib); without them the library and
# its tests still build. OpenImageIO comes through pkg-config: Debian 12's CMake package config
# names /usr/include/opencv4, which only exists with OpenCV installed.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(OIIO QUIET IMPORTED_TARGET OpenImageIO)
endif()
find_package(ZLIB QUIET)
# GDCM (Debian libgdcm-dev) reads DICOM series; optional: without it DICOM input is refused
# with a message saying so. HSO_WITH_DICOM=OFF leaves it out even when installed.
option(HSO_WITH_DICOM "Build the DICOM reader when GDCM is found" ON)
if(HSO_WITH_DICOM)
  find_package(GDCM CONFIG QUIET)
endif()
if(ZLIB_FOUND)
  add_subdirectory(tools)
else()
  message(STATUS "hso: zlib not found; tools and tests are not built")
endif()

# The datasets of ../shared/data (tests use the small ones; they are never copied in).
set(HSO_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Directory holding the shared datasets")

if(HSO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HSO_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
