# Command-line tools. The only code in the project that uses OpenImageIO and zlib.

# File formats, options and presets (zlib only; the tests use it too).
add_library(hso_tools_io STATIC
  common/cli.cpp
  common/datasets.cpp
  common/engine_session.cpp
  common/json_writer.cpp
  common/progress.cpp
  common/progress_bar.cpp
  common/transfer_function_file.cpp
  common/volume_file.cpp
  common/volume_statistics.cpp
  common/formats/header_text.cpp
  common/formats/metaimage_reader.cpp
  common/formats/nifti_reader.cpp
  common/formats/nrrd_reader.cpp
  common/formats/payload_reader.cpp
  common/formats/sample_type.cpp
  common/formats/slice_list.cpp
  common/formats/text_samples.cpp
  common/formats/volume_formats.cpp
  common/formats/volume_header.cpp)
target_include_directories(hso_tools_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hso_tools_io PUBLIC hso ZLIB::ZLIB Threads::Threads)

if(NOT OIIO_FOUND)
  message(STATUS "hso: OpenImageIO not found; the command-line tools are not built")
  return()
endif()

# Image output through OpenImageIO.
add_library(hso_tools_image STATIC common/image_file.cpp common/formats/slice_stack_reader.cpp)
target_link_libraries(hso_tools_image PUBLIC hso_tools_io PkgConfig::OIIO)

add_executable(hso-render hso_render.cpp)
target_link_libraries(hso-render PRIVATE hso_tools_image)

add_executable(hso-info hso_info.cpp)
target_link_libraries(hso-info PRIVATE hso_tools_image)

add_executable(hso-diff hso_diff.cpp)
target_link_libraries(hso-diff PRIVATE hso_tools_image)
