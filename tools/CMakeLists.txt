# Command-line tools. The only code in the project that uses OpenImageIO and zlib.
add_library(hso_tools_common STATIC
  common/cli.cpp
  common/datasets.cpp
  common/engine_session.cpp
  common/image_file.cpp
  common/json_writer.cpp
  common/progress.cpp
  common/transfer_function_file.cpp
  common/volume_file.cpp)
target_include_directories(hso_tools_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hso_tools_common PUBLIC hso PkgConfig::OIIO ZLIB::ZLIB Threads::Threads)

add_executable(hso-render hso_render.cpp)
target_link_libraries(hso-render PRIVATE hso_tools_common)
