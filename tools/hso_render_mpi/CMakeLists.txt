# hso-render-mpi: needs an MPI (Debian: libopenmpi-dev openmpi-bin) and IceT. Debian ships IceT
# only inside ParaView: with paraview-dev installed it is found under /usr; without it,
# unpack_icet.sh DIR unpacks the two ParaView packages (no install, no dependencies pulled in:
# IceT's core needs only libc and libm, its MPI layer libmpi) and HSO_ICET_ROOT=DIR points here.
find_package(MPI REQUIRED COMPONENTS CXX)

# ParaView names its copy libvtkIceTCore-pvX.Y; a standalone IceT install, libIceTCore.
file(GLOB _hso_icet_includes "${HSO_ICET_ROOT}/usr/include/paraview-*/vtkicet/src/include"
     "/usr/include/paraview-*/vtkicet/src/include")
find_path(HSO_ICET_INCLUDE_DIR IceTMPI.h HINTS ${_hso_icet_includes} "${HSO_ICET_ROOT}/include")
file(GLOB _hso_icet_cores "${HSO_ICET_ROOT}/usr/lib/*/libvtkIceTCore-pv*.so" "/usr/lib/*/libvtkIceTCore-pv*.so")
if(_hso_icet_cores AND NOT HSO_ICET_CORE_LIBRARY)
  list(GET _hso_icet_cores 0 _core)
  string(REPLACE "IceTCore" "IceTMPI" _mpi "${_core}")
  set(HSO_ICET_CORE_LIBRARY "${_core}" CACHE FILEPATH "IceT core library")
  set(HSO_ICET_MPI_LIBRARY "${_mpi}" CACHE FILEPATH "IceT MPI library")
endif()
find_library(HSO_ICET_CORE_LIBRARY NAMES IceTCore HINTS "${HSO_ICET_ROOT}/lib")
find_library(HSO_ICET_MPI_LIBRARY NAMES IceTMPI HINTS "${HSO_ICET_ROOT}/lib")
if(NOT HSO_ICET_INCLUDE_DIR OR NOT HSO_ICET_CORE_LIBRARY OR NOT HSO_ICET_MPI_LIBRARY)
  message(FATAL_ERROR "HSO_BUILD_MPI: IceT not found (install paraview-dev, or run "
                      "tools/hso_render_mpi/unpack_icet.sh DIR and pass -DHSO_ICET_ROOT=DIR)")
endif()
message(STATUS "hso: IceT ${HSO_ICET_CORE_LIBRARY}; MPI ${MPI_CXX_VERSION}")

add_executable(hso-render-mpi hso_render_mpi.cpp icet_compositor.cpp rank_agreement.cpp)
# IceT's and MPI's headers are not ours to keep -Werror clean.
target_include_directories(hso-render-mpi SYSTEM PRIVATE ${HSO_ICET_INCLUDE_DIR})
target_include_directories(hso-render-mpi PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(hso-render-mpi PRIVATE hso_tools_oiio MPI::MPI_CXX ${HSO_ICET_MPI_LIBRARY} ${HSO_ICET_CORE_LIBRARY})
install(TARGETS hso-render-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set_target_properties(hso-render-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tools")  # beside the other tools
