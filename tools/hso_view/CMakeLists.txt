# hso-view: the volume in a browser (see main.cpp). The page in page/ is compiled in.
set(page_files index.html viewer.css boot.js tf_editor.js orientation_cube.js slice_panes.js clip_controls.js label_list.js viewer.js)
list(TRANSFORM page_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/page/)
string(REPLACE ";" "|" page_files_arg "${page_files}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp "-DFILES=${page_files_arg}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  DEPENDS ${page_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  COMMENT "Embedding hso-view's page"
  VERBATIM)

add_executable(hso-view
  main.cpp
  frame_renderer.cpp
  frame_request.cpp
  view_server.cpp
  http_text.cpp
  preset_fit.cpp
  slice_panes.cpp
  volume_requests.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp)
# Beside hso-render (build/tools/), where the README and the tests look for the tools.
set_target_properties(hso-view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/..)
target_include_directories(hso-view PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hso-view PRIVATE hso_tools_oiio ${HSO_DICOM_LIB} Boost::headers Threads::Threads)
if(TARGET hso-dicom-reader)
  add_dependencies(hso-view hso-dicom-reader)  # the DICOM reader's helper, beside it in build/tools/
endif()
include(GNUInstallDirs)
install(TARGETS hso-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
