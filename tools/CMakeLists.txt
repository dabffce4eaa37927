# Command-line tools. The only code in the project that uses OpenImageIO and zlib.

# File formats, options and presets (zlib only; the tests use it too).
add_library(hso_tools_io STATIC
  common/cli.cpp
  common/colormaps.cpp
  common/datasets.cpp
  common/brick_layout.cpp
  common/brick_render.cpp
  common/byte_size.cpp
  common/engine_session.cpp
  common/json_writer.cpp
  common/orientation.cpp
  common/payload_copy.cpp
  common/process_memory.cpp
  common/progress.cpp
  common/progress_bar.cpp
  common/render_options.cpp
  common/regular_file.cpp
  common/replace_file.cpp
  common/scene_transfer_function.cpp
  common/transfer_function_file.cpp
  common/label_table_file.cpp
  common/volume_box.cpp
  common/volume_file.cpp
  common/volume_scan.cpp
  common/volume_statistics.cpp
  common/work_estimate.cpp
  common/work_grid.cpp
  common/formats/dicom_child.cpp
  common/formats/directory_tree.cpp
  common/formats/header_text.cpp
  common/formats/metaimage_reader.cpp
  common/formats/nifti_reader.cpp
  common/formats/nrrd_reader.cpp
  common/formats/payload_box.cpp
  common/formats/payload_reader.cpp
  common/formats/sample_type.cpp
  common/formats/slice_list.cpp
  common/formats/text_samples.cpp
  common/formats/volume_formats.cpp
  common/formats/volume_header.cpp)
target_include_directories(hso_tools_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hso_tools_io PUBLIC hso ZLIB::ZLIB Threads::Threads)
# libhso_io.so is made of these objects (io/CMakeLists.txt), so they are built position
# independent when it is built.
if(HSO_BUILD_SHARED)
  set_target_properties(hso_tools_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

if(NOT OIIO_FOUND)
  message(STATUS "hso: OpenImageIO not found; the command-line tools are not built")
  return()
endif()

# Image files through OpenImageIO: writes all or nothing, reads with their claimed sizes checked,
# slice stacks.
add_library(hso_tools_image STATIC
  common/image_claim.cpp
  common/image_encode.cpp
  common/image_file.cpp
  common/movie_file.cpp
  common/formats/slice_stack_reader.cpp)
target_link_libraries(hso_tools_image PUBLIC hso_tools_io PkgConfig::OIIO)
if(HSO_BUILD_SHARED)
  set_target_properties(hso_tools_image PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# DICOM series through GDCM (optional). The tools that link it define HSO_HAVE_DICOM and call
# enable_dicom(). GDCM itself runs only in hso-dicom-reader; the side that starts it
# (dicom_child.cpp) needs no GDCM, so it is in hso_tools_io and libhso_io reads DICOM through
# the same helper without linking GDCM.
if(GDCM_FOUND AND TARGET gdcmMSFF)
  message(STATUS "hso: GDCM ${GDCM_VERSION} found; the DICOM reader is built")
  add_library(hso_tools_dicom STATIC common/formats/dicom_reader.cpp common/formats/dicom_header.cpp)
  # GDCM's headers are not -Werror clean: the imported target's include directory is SYSTEM.
  target_link_libraries(hso_tools_dicom PUBLIC hso_tools_io PRIVATE gdcmMSFF)
  target_compile_definitions(hso_tools_dicom INTERFACE HSO_HAVE_DICOM=1)
  set(HSO_DICOM_LIB hso_tools_dicom)
  # GDCM runs in hso-dicom-reader, a process of its own started with posix_spawn for each load
  # (common/formats/dicom_child.h): GDCM aborts on some damaged files, and a forked copy of a
  # multithreaded tool must not run the reader. The tools look for it next to themselves (it is
  # built into and installed in the same directory), then at $HSO_DICOM_READER (set by CTest
  # for the test executables in tests/), then in the configured install bin directory.
  include(GNUInstallDirs)
  set_property(SOURCE common/formats/dicom_child.cpp APPEND PROPERTY COMPILE_DEFINITIONS
               HSO_DICOM_READER_INSTALL_DIR="${CMAKE_INSTALL_FULL_BINDIR}")
  add_executable(hso-dicom-reader hso_dicom_reader.cpp)
  target_link_libraries(hso-dicom-reader PRIVATE hso_tools_dicom)
  install(TARGETS hso-dicom-reader RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  message(STATUS "hso: GDCM not found; DICOM input is refused (install libgdcm-dev)")
  set(HSO_DICOM_LIB "")
endif()

add_executable(hso-render hso_render.cpp hso_render_bricks.cpp)
target_link_libraries(hso-render PRIVATE hso_tools_image ${HSO_DICOM_LIB})

add_executable(hso-info hso_info.cpp)
target_link_libraries(hso-info PRIVATE hso_tools_image ${HSO_DICOM_LIB})

# Building a tool that reads DICOM builds the helper it runs (--target hso-render is enough).
if(TARGET hso-dicom-reader)
  add_dependencies(hso-render hso-dicom-reader)
  add_dependencies(hso-info hso-dicom-reader)
endif()

add_executable(hso-diff hso_diff.cpp)
target_link_libraries(hso-diff PRIVATE hso_tools_image)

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
target_link_libraries(hso-bench PRIVATE hso_tools_image hso_oracle)

# hso-bench's VolPack peer (Debian libvolpack1-dev): a program of its own that hso-bench runs
# as a child process, built beside it, so hso-bench itself never links VolPack.
find_path(HSO_VOLPACK_INCLUDE_DIR volpack.h)
find_library(HSO_VOLPACK_LIBRARY volpack)
if(HSO_VOLPACK_INCLUDE_DIR AND HSO_VOLPACK_LIBRARY)
  message(STATUS "hso: VolPack found (${HSO_VOLPACK_LIBRARY}); hso-volpack-peer is built")
  add_executable(hso-volpack-peer hso_bench/volpack_peer.cpp)
  target_include_directories(hso-volpack-peer SYSTEM PRIVATE ${HSO_VOLPACK_INCLUDE_DIR})
  target_link_libraries(hso-volpack-peer PRIVATE hso_tools_io ${HSO_VOLPACK_LIBRARY} m)
  add_dependencies(hso-bench hso-volpack-peer)
else()
  message(STATUS "hso: VolPack not found; hso-bench's VolPack peer is skipped (install libvolpack1-dev)")
endif()

# The policy study behind the defaults (docs/DESIGN.md); needs valgrind's callgrind.h.
include(CheckIncludeFileCXX)
check_include_file_cxx(valgrind/callgrind.h HSO_HAVE_CALLGRIND_H)
if(HSO_HAVE_CALLGRIND_H)
  add_executable(hso-policy-study policy_study/policy_study.cpp)
  target_link_libraries(hso-policy-study PRIVATE hso_tools_io)
endif()
