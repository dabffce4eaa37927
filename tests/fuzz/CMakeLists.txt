# libFuzzer targets (HSO_FUZZ=ON, clang only): the volume-file readers through load_volume,
# the transfer-function parser, and random render descs checked against HSO_ACCEL_NONE.
# Everything in a fuzz build is compiled with -fsanitize=fuzzer-no-link,address,undefined
# (see the top-level CMakeLists.txt); the targets link libFuzzer itself.
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
#         -DHSO_FUZZ=ON -DHSO_BUILD_TESTS=OFF && cmake --build build-fuzz --target hso_fuzz
#   tests/fuzz/run_fuzzers.sh build-fuzz 60
if(NOT TARGET hso_tools_zlib)
  message(FATAL_ERROR "HSO_FUZZ needs zlib (the volume-file readers)")
endif()

set(HSO_FUZZ_TARGETS fuzz_volume_file fuzz_transfer_function fuzz_render)
foreach(target IN LISTS HSO_FUZZ_TARGETS)
  add_executable(${target} ${target}.cpp)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE hso_tools_zlib)
endforeach()
add_custom_target(hso_fuzz DEPENDS ${HSO_FUZZ_TARGETS})

# Replay each seed corpus once (a regression test of the seeds; no fuzzing).
if(HSO_BUILD_TESTS)
  foreach(target IN LISTS HSO_FUZZ_TARGETS)
    string(REPLACE "fuzz_" "" corpus ${target})
    add_test(NAME ${target}_seeds COMMAND ${target} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  endforeach()
endif()
