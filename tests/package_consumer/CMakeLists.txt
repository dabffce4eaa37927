# A tiny C program built out of tree against an installed hso, the way a user's project would:
# find_package(hso) and the hso::hso target. CI configures it with CMAKE_PREFIX_PATH set to the
# install prefix (see run.sh).
cmake_minimum_required(VERSION 3.16)
project(hso_package_consumer LANGUAGES C)

find_package(hso 0.3 REQUIRED CONFIG)
add_executable(hso_consumer consumer.c)
set_target_properties(hso_consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_link_libraries(hso_consumer PRIVATE hso::hso)
