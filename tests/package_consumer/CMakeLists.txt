# Tiny C programs built out of tree against an installed hso, the way a user's project would:
# find_package(hso) and the hso::hso target, and the io component's hso::hso_io (the tools'
# readers). CI configures it with CMAKE_PREFIX_PATH set to the install prefix (see run.sh).
cmake_minimum_required(VERSION 3.16)
project(hso_package_consumer LANGUAGES C)

find_package(hso 0.6 REQUIRED CONFIG COMPONENTS io)
add_executable(hso_consumer consumer.c)
set_target_properties(hso_consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_link_libraries(hso_consumer PRIVATE hso::hso)

add_executable(hso_io_consumer io_consumer.c)
set_target_properties(hso_io_consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_link_libraries(hso_io_consumer PRIVATE hso::hso_io)
