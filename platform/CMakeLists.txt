# The thin OS layer. Its objects go into libhso.a, so users link one library.
add_library(hso_platform OBJECT
  src/clock_posix.cpp
  src/cpu.cpp
  src/thread_posix.cpp)
target_include_directories(hso_platform PUBLIC include)
set_target_properties(hso_platform PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(hso_platform PRIVATE -fno-exceptions -fno-rtti)
