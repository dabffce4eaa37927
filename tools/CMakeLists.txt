# Command-line tools. The only code in the project that uses OpenImageIO, zlib and GDCM.

# tools/common, one folder per library, each folder one more dependency than the one below it:
#   core/  hso_tools_core  the engine and the C++ standard library: options, presets, transfer
#                          functions, cameras, the engine session, bricks' layout, file helpers
#   zlib/  hso_tools_zlib  + zlib: the volume-file readers (raw, NRRD, MetaImage, NIfTI-1), box
#                          reads and the brick renderer (the tests use it too)
#   oiio/  hso_tools_oiio  + OpenImageIO: image files (all or nothing), movies, slice stacks
#   gdcm/  hso_tools_gdcm  + GDCM: DICOM series (optional), run only in hso-dicom-reader
# Each is included by its path ("common/zlib/volume_file.h"), so an include says what it needs.
add_library(hso_tools_core STATIC
  common/core/brick_layout.cpp
  common/core/byte_size.cpp
  common/core/cli.cpp
  common/core/colormaps.cpp
  common/core/datasets.cpp
  common/core/dicom_child.cpp
  common/core/directory_tree.cpp
  common/core/engine_session.cpp
  common/core/header_text.cpp
  common/core/json_writer.cpp
  common/core/label_table_file.cpp
  common/core/orientation.cpp
  common/core/payload_copy.cpp
  common/core/process_memory.cpp
  common/core/progress.cpp
  common/core/progress_bar.cpp
  common/core/regular_file.cpp
  common/core/render_options.cpp
  common/core/replace_file.cpp
  common/core/sample_type.cpp
  common/core/scene_transfer_function.cpp
  common/core/slice_list.cpp
  common/core/transfer_function_file.cpp
  common/core/volume.cpp
  common/core/volume_statistics.cpp
  common/core/work_estimate.cpp
  common/core/work_grid.cpp)
target_include_directories(hso_tools_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hso_tools_core PUBLIC hso Threads::Threads)

add_library(hso_tools_zlib STATIC
  common/zlib/brick_render.cpp
  common/zlib/metaimage_reader.cpp
  common/zlib/nifti_reader.cpp
  common/zlib/nrrd_reader.cpp
  common/zlib/payload_box.cpp
  common/zlib/payload_reader.cpp
  common/zlib/text_samples.cpp
  common/zlib/volume_box.cpp
  common/zlib/volume_file.cpp
  common/zlib/volume_formats.cpp
  common/zlib/volume_header.cpp
  common/zlib/volume_scan.cpp)
target_link_libraries(hso_tools_zlib PUBLIC hso_tools_core ZLIB::ZLIB)
# libhso_io.so is made of these objects (io/CMakeLists.txt), so they are built position
# independent when it is built.
if(HSO_BUILD_SHARED)
  set_target_properties(hso_tools_core hso_tools_zlib PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

if(NOT OIIO_FOUND)
  message(STATUS "hso: OpenImageIO not found; the command-line tools are not built")
  return()
endif()

# Image files through OpenImageIO: writes all or nothing, reads with their claimed sizes checked,
# movies, slice stacks (read through zlib/'s format registry, hence on hso_tools_zlib).
add_library(hso_tools_oiio STATIC
  common/oiio/image_claim.cpp
  common/oiio/image_encode.cpp
  common/oiio/image_file.cpp
  common/oiio/movie_file.cpp
  common/oiio/slice_stack_reader.cpp)
target_link_libraries(hso_tools_oiio PUBLIC hso_tools_zlib PkgConfig::OIIO)
if(HSO_BUILD_SHARED)
  set_target_properties(hso_tools_oiio PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# DICOM series through GDCM (optional). The tools that link it define HSO_HAVE_DICOM and call
# enable_dicom(). GDCM itself runs only in hso-dicom-reader; the side that starts it
# (core/dicom_child.cpp) needs no GDCM, so it is in hso_tools_core and libhso_io reads DICOM
# through the same helper without linking GDCM.
if(GDCM_FOUND AND TARGET gdcmMSFF)
  message(STATUS "hso: GDCM ${GDCM_VERSION} found; the DICOM reader is built")
  add_library(hso_tools_gdcm STATIC
    common/gdcm/dicom_header.cpp
    common/gdcm/dicom_reader.cpp)
  # GDCM's headers are not -Werror clean: the imported target's include directory is SYSTEM.
  target_link_libraries(hso_tools_gdcm PUBLIC hso_tools_zlib PRIVATE gdcmMSFF)
  target_compile_definitions(hso_tools_gdcm INTERFACE HSO_HAVE_DICOM=1)
  set(HSO_DICOM_LIB hso_tools_gdcm)
  # GDCM runs in hso-dicom-reader, a process of its own started with posix_spawn for each load
  # (common/core/dicom_child.h): GDCM aborts on some damaged files, and a forked copy of a
  # multithreaded tool must not run the reader. The tools look for it next to themselves (it is
  # built into and installed in the same directory), then at $HSO_DICOM_READER (set by CTest
  # for the test executables in tests/), then in the configured install bin directory.
  include(GNUInstallDirs)
  set_property(SOURCE common/core/dicom_child.cpp APPEND PROPERTY COMPILE_DEFINITIONS
               HSO_DICOM_READER_INSTALL_DIR="${CMAKE_INSTALL_FULL_BINDIR}")
  add_executable(hso-dicom-reader hso_dicom_reader.cpp)
  target_link_libraries(hso-dicom-reader PRIVATE hso_tools_gdcm)
  install(TARGETS hso-dicom-reader RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  message(STATUS "hso: GDCM not found; DICOM input is refused (install libgdcm-dev)")
  set(HSO_DICOM_LIB "")
endif()

add_executable(hso-render hso_render.cpp hso_render_bricks.cpp)
target_link_libraries(hso-render PRIVATE hso_tools_oiio ${HSO_DICOM_LIB})

add_executable(hso-info hso_info.cpp)
target_link_libraries(hso-info PRIVATE hso_tools_oiio ${HSO_DICOM_LIB})

# Building a tool that reads DICOM builds the helper it runs (--target hso-render is enough).
if(TARGET hso-dicom-reader)
  add_dependencies(hso-render hso-dicom-reader)
  add_dependencies(hso-info hso-dicom-reader)
endif()

add_executable(hso-diff hso_diff.cpp)
target_link_libraries(hso-diff PRIVATE hso_tools_oiio)

# hso-render-mpi: sort-last rendering of bricks under MPI, composited with IceT (optional).
if(HSO_BUILD_MPI)
  add_subdirectory(hso_render_mpi)
endif()

# hso-view: the volume in a browser; its HTTP server is Boost.Beast (header-only; Debian
# libboost-dev), which bounds what cpp-httplib 0.11 could not (docs/VIEWER.md, "Limits").
find_package(Boost 1.70 QUIET)
if(Boost_FOUND)
  add_subdirectory(hso_view)
else()
  message(STATUS "hso: Boost (libboost-dev) not found; hso-view is not built")
endif()

# libhso_io (tools/include/hso/hso_io.h): the readers, presets and camera above for C programs,
# and libhso_io.so for Python; see io/CMakeLists.txt.
add_subdirectory(io)

if(NOT HSO_BUILD_BENCH)
  return()
endif()

# hso-bench: the paper's experiment, speed against error, scaling, and the oracle (the
# benchmark-only hso_oracle library, on the engine's internals). Not run in CI.
add_executable(hso-bench
  hso_bench/analytic.cpp
  hso_bench/child_process.cpp
  hso_bench/cpu_pinning.cpp
  hso_bench/datasets_bench.cpp
  hso_bench/experiment_baseline.cpp
  hso_bench/experiment_error.cpp
  hso_bench/experiment_frames.cpp
  hso_bench/experiment_growth.cpp
  hso_bench/experiment_knobs.cpp
  hso_bench/experiment_levels.cpp
  hso_bench/experiment_paper.cpp
  hso_bench/experiment_scaling.cpp
  hso_bench/experiment_volpack.cpp
  hso_bench/histogram.cpp
  hso_bench/image_metrics.cpp
  hso_bench/image_read.cpp
  hso_bench/knob_front.cpp
  hso_bench/machine.cpp
  hso_bench/main.cpp
  hso_bench/methods.cpp
  hso_bench/options.cpp
  hso_bench/peer_images.cpp
  hso_bench/peer_process.cpp
  hso_bench/peer_scene.cpp
  hso_bench/experiment_peers.cpp
  hso_bench/plot.cpp
  hso_bench/render_process.cpp
  hso_bench/report.cpp
  hso_bench/step_search.cpp
  hso_bench/resample.cpp
  hso_bench/scene.cpp
  hso_bench/simd_support.cpp
  hso_bench/targets.cpp
  hso_bench/traversal_timing.cpp
  hso_bench/volpack_driver.cpp
  hso_bench/vtk_driver.cpp)
target_compile_definitions(hso-bench PRIVATE
  HSO_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  HSO_BENCH_TF_DIR="${CMAKE_CURRENT_SOURCE_DIR}/hso_bench/transfer_functions"
  HSO_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HSO_BENCH_VTK_PEER_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/hso_bench/vtk_peer.py"
  HSO_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_link_libraries(hso-bench PRIVATE hso_tools_oiio hso_oracle)

# hso-bench's VolPack peer (Debian libvolpack1-dev): a program of its own that hso-bench runs
# as a child process, built beside it, so hso-bench itself never links VolPack.
find_path(HSO_VOLPACK_INCLUDE_DIR volpack.h)
find_library(HSO_VOLPACK_LIBRARY volpack)
if(HSO_VOLPACK_INCLUDE_DIR AND HSO_VOLPACK_LIBRARY)
  message(STATUS "hso: VolPack found (${HSO_VOLPACK_LIBRARY}); hso-volpack-peer is built")
  add_executable(hso-volpack-peer hso_bench/volpack_peer.cpp)
  target_include_directories(hso-volpack-peer SYSTEM PRIVATE ${HSO_VOLPACK_INCLUDE_DIR})
  target_link_libraries(hso-volpack-peer PRIVATE hso_tools_zlib ${HSO_VOLPACK_LIBRARY} m)
  add_dependencies(hso-bench hso-volpack-peer)
else()
  message(STATUS "hso: VolPack not found; hso-bench's VolPack peer is skipped (install libvolpack1-dev)")
endif()

# The policy study behind the defaults (docs/DESIGN.md); needs valgrind's callgrind.h.
include(CheckIncludeFileCXX)
check_include_file_cxx(valgrind/callgrind.h HSO_HAVE_CALLGRIND_H)
if(HSO_HAVE_CALLGRIND_H)
  add_executable(hso-policy-study policy_study/policy_study.cpp)
  target_link_libraries(hso-policy-study PRIVATE hso_tools_zlib)
endif()
