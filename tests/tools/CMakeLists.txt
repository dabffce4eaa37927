# The tools' tests: file readers, bricks, libhso_io, the command-line tools, hso-view.

# Volume file formats (NRRD, MetaImage, NIfTI-1): well-formed and malformed headers.
add_library(hso_format_fixtures STATIC formats/format_fixtures.cpp)
target_include_directories(hso_format_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hso_format_fixtures PUBLIC ZLIB::ZLIB)
add_executable(hso_formats_tests ${HSO_DOCTEST_MAIN} formats_test.cpp anatomical_views_test.cpp reader_limits_test.cpp transfer_function_fit_test.cpp
  volume_box_test.cpp brick_layout_test.cpp work_cut_test.cpp)
target_link_libraries(hso_formats_tests PRIVATE hso_tools_zlib hso_format_fixtures doctest::doctest)
# volume_box_test.cpp compares a box of a shared dataset with the whole read (skipped without it).
target_compile_definitions(hso_formats_tests PRIVATE HSO_DATA_DIR="${HSO_DATA_DIR}")
add_test(NAME formats COMMAND hso_formats_tests)
set_tests_properties(formats PROPERTIES SKIP_RETURN_CODE 77)

if(TARGET hso_tools_oiio)
  # Slice stacks go through OpenImageIO.
  add_executable(hso_slice_stack_tests ${HSO_DOCTEST_MAIN} slice_stack_test.cpp)
  target_link_libraries(hso_slice_stack_tests PRIVATE hso_tools_oiio hso_format_fixtures doctest::doctest)
  add_test(NAME slice_stacks COMMAND hso_slice_stack_tests)
endif()

# DICOM series (GDCM): fixtures written by the tests with GDCM (dicom_fixtures.h), then read back
# voxel for voxel (dicom_read_test.cpp) or refused with their messages (dicom_refusals_test.cpp);
# dicom_tools_test.cpp runs the reader's helper, hso-info and hso-render on them.
# The reader runs GDCM in hso-dicom-reader (tools/common/core/dicom_child.h), which a program
# finds next to itself; the test executable lives in tests/, not tools/, so it is told the
# helper's path in HSO_DICOM_READER (the generator expression names the file this build made,
# whatever the build directory or generator; a compile definition would also be baked into a
# binary that outlives the build tree). hso-info and hso-render find theirs beside them.
# The test starts a helper per load (about a hundred): TIMEOUT makes a hang fail the test
# instead of using up the CI job (10-15 s Release, 16-43 s ASan, on two cores).
if(TARGET hso_tools_gdcm AND TARGET hso-render AND TARGET hso-dicom-reader)
  add_executable(hso_dicom_tests ${HSO_DOCTEST_MAIN} dicom_fixtures.cpp dicom_read_test.cpp dicom_refusals_test.cpp
                 dicom_tools_test.cpp)
  target_link_libraries(hso_dicom_tests PRIVATE hso_tools_gdcm hso_tools_oiio hso_format_fixtures gdcmMSFF doctest::doctest)
  add_dependencies(hso_dicom_tests hso-dicom-reader)
  add_test(NAME dicom COMMAND ${CMAKE_COMMAND} -E env HSO_INFO=$<TARGET_FILE:hso-info> HSO_RENDER=$<TARGET_FILE:hso-render>
           HSO_DICOM_READER=$<TARGET_FILE:hso-dicom-reader> $<TARGET_FILE:hso_dicom_tests>)
  set_tests_properties(dicom PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()

# libhso_io (tools/include/hso/hso_io.h) against the tools it wraps: readers, messages, presets,
# transfer-function tables, the orbit camera, and a render equal to hso-render's PNG.
if(TARGET hso_io AND TARGET hso-render)
  add_executable(hso_io_tests ${HSO_DOCTEST_MAIN} io/hso_io_test.cpp)
  target_link_libraries(hso_io_tests PRIVATE hso_io hso_tools_oiio hso_format_fixtures doctest::doctest)
  add_test(NAME io_library COMMAND ${CMAKE_COMMAND} -E env HSO_RENDER=$<TARGET_FILE:hso-render> $<TARGET_FILE:hso_io_tests>)
endif()

# The command-line tools: hso-info, hso-render --turntable, hso-diff, slice stacks.
if(TARGET hso-render AND TARGET hso-info AND TARGET hso-diff AND Python3_Interpreter_FOUND)
  add_test(NAME tools_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE_DIR:hso-render>)
  # hso-render --max-memory / --bricks against the whole render (NumPy writes the volumes).
  add_test(NAME render_bricks COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/render_bricks_test.py
           $<TARGET_FILE_DIR:hso-render> ${HSO_DATA_DIR})
  set_tests_properties(render_bricks PROPERTIES SKIP_RETURN_CODE 77)
endif()

# Hostile input for hso-render (issue 5): corrupt, truncated and lying files, bad transfer
# functions, absurd options; each must give a clear message, a non-zero exit and no output.
# (tests/tools/cli/hostile_input_test.py --known-failures runs the cases of bugs not fixed yet.)
if(TARGET hso-render AND Python3_Interpreter_FOUND)
  add_test(NAME cli_hostile_input
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_input_test.py $<TARGET_FILE:hso-render> -j 2)
endif()

# Write safety (issue 14): failed writes (ulimit -f) keep the old file and leave no temporary,
# planted symlinks are never written through, bad outputs fail before the render, hso-diff
# refuses lying image headers before allocating, --json stays valid JSON for any file name.
if(TARGET hso-render AND TARGET hso-diff AND Python3_Interpreter_FOUND)
  add_test(NAME cli_write_safety
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/write_safety_test.py $<TARGET_FILE:hso-render>
                   $<TARGET_FILE:hso-diff> -j 2)
endif()

# hso-view (issue 13): its HTTP side (token, assets, frames equal to hso-render's files, bad
# requests, a newer frame cancelling the one in flight, shutdown), what the page's controls ask
# of it (issue 29: modes, views, clipping, slices, label maps, presets), then the page in
# headless chromium through Selenium (skips without chromium, chromedriver or python3-selenium).
# Debian's python3 is the one python3-selenium installs into.
if(TARGET hso-view AND TARGET hso-render AND Python3_Interpreter_FOUND)
  set(view_python ${Python3_EXECUTABLE})
  if(EXISTS /usr/bin/python3)
    set(view_python /usr/bin/python3)
  endif()
  add_test(NAME view_api COMMAND ${view_python} ${CMAKE_CURRENT_SOURCE_DIR}/view/view_api_test.py
                                 $<TARGET_FILE:hso-view> $<TARGET_FILE:hso-render> ${HSO_DATA_DIR})
  add_test(NAME view_features COMMAND ${view_python} ${CMAKE_CURRENT_SOURCE_DIR}/view/view_features_test.py
                                      $<TARGET_FILE:hso-view> $<TARGET_FILE:hso-render> ${HSO_DATA_DIR})
  add_test(NAME view_browser COMMAND ${view_python} ${CMAKE_CURRENT_SOURCE_DIR}/view/view_browser_test.py
                                     $<TARGET_FILE:hso-view> $<TARGET_FILE:hso-render> ${HSO_DATA_DIR})
  # Issue 27: hostile connections, headers and bodies, over raw sockets (view_load.py measures
  # the same under load; it times things, so it is not a test).
  add_test(NAME view_limits COMMAND ${view_python} ${CMAKE_CURRENT_SOURCE_DIR}/view/view_limits_test.py
                                    $<TARGET_FILE:hso-view> ${HSO_DATA_DIR})
  set_tests_properties(view_api view_features view_browser view_limits PROPERTIES SKIP_RETURN_CODE 77 LABELS "view")
endif()

# The other tests that start tool processes (hso-render, hso-info, hso-view, some reading DICOM
# through hso-dicom-reader): a hang in a child fails the test instead of using up the CI job.
# 1500 s is CTest's own default when include(CTest) sets one (enable_testing() alone sets
# none): about ten times the slowest of them, cli_hostile_input (70 s Release, 140 s ASan, with
# ctest -j2 on two cores).
foreach(spawning_test io_library tools_cli cli_hostile_input cli_write_safety view_api view_features view_browser view_limits)
  if(TEST ${spawning_test})
    set_tests_properties(${spawning_test} PROPERTIES TIMEOUT 1500)
  endif()
endforeach()

# hso-render-mpi (HSO_BUILD_MPI): mpirun -np 4 against hso-render on a shared dataset.
if(TARGET hso-render-mpi)
  add_test(NAME render_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_mpi_test.sh
           $<TARGET_FILE_DIR:hso-render> ${HSO_DATA_DIR} ${MPIEXEC_EXECUTABLE})
  set_tests_properties(render_mpi PROPERTIES LABELS mpi TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()
