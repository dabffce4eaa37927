# hso-bench's tests: its peers' scenes and drivers, the knobs' front, the report's first table.

# hso-bench's VTK peer: the scene its driver is told (camera, spacing, control points) is
# hso-render's. Pure translation, no VTK and no timing, so it runs everywhere.
add_executable(hso_peer_scene_tests ${HSO_DOCTEST_MAIN} peer_scene_test.cpp
  ${PROJECT_SOURCE_DIR}/tools/hso_bench/peer_scene.cpp ${PROJECT_SOURCE_DIR}/tools/hso_bench/scene.cpp)
target_include_directories(hso_peer_scene_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(hso_peer_scene_tests PRIVATE hso_tools_zlib doctest::doctest)
add_test(NAME peer_scene COMMAND hso_peer_scene_tests)

# hso-bench's VolPack peer (built where libvolpack1-dev is): its image of a small generated
# volume against hso's, and against hso's shifted half a pixel and seen from behind (which must
# differ more), so a wrong half-pixel offset or depth sign in the driver fails. A few seconds.
if(TARGET hso-volpack-peer)
  add_executable(hso_volpack_peer_tests ${HSO_DOCTEST_MAIN} volpack_peer_test.cpp
    ${PROJECT_SOURCE_DIR}/tools/hso_bench/volpack_driver.cpp ${PROJECT_SOURCE_DIR}/tools/hso_bench/peer_process.cpp
    ${PROJECT_SOURCE_DIR}/tools/hso_bench/child_process.cpp ${PROJECT_SOURCE_DIR}/tools/hso_bench/scene.cpp)
  target_include_directories(hso_volpack_peer_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools)
  target_link_libraries(hso_volpack_peer_tests PRIVATE hso_tools_zlib doctest::doctest)
  add_test(NAME volpack_peer COMMAND hso_volpack_peer_tests)
  set_tests_properties(volpack_peer PROPERTIES TIMEOUT 300
                       ENVIRONMENT "HSO_VOLPACK_PEER=$<TARGET_FILE:hso-volpack-peer>")
endif()

# hso-bench's knobs section: the log-linear interpolation of a plain step front (no timing).
add_executable(hso_knob_front_tests ${HSO_DOCTEST_MAIN} knob_front_test.cpp
  ${PROJECT_SOURCE_DIR}/tools/hso_bench/knob_front.cpp)
target_include_directories(hso_knob_front_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(hso_knob_front_tests PRIVATE doctest::doctest)
add_test(NAME knob_front COMMAND hso_knob_front_tests)

# hso-bench's one-thread comparisons pinned to one CPU (cpu_pinning.h): the pin holds for the
# thread and the processes it starts, and is undone. No timing asserted.
add_executable(hso_cpu_pinning_tests ${HSO_DOCTEST_MAIN} cpu_pinning_test.cpp
  ${PROJECT_SOURCE_DIR}/tools/hso_bench/cpu_pinning.cpp)
target_include_directories(hso_cpu_pinning_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(hso_cpu_pinning_tests PRIVATE doctest::doctest)
add_test(NAME cpu_pinning COMMAND hso_cpu_pinning_tests)

# hso-bench's report opens with the frame times (issue 28): the section's structure on hydrogen.
if(TARGET hso-bench)
  add_test(NAME bench_frames COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_frames_test.sh
           $<TARGET_FILE:hso-bench> ${HSO_DATA_DIR})
  set_tests_properties(bench_frames PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
