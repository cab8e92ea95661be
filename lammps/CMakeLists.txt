# pair_style crumble for LAMMPS and the crumble-lmp driver: built only where Debian's
# liblammps-dev (LAMMPS 2022) is installed (tools/install-deps.sh, optional).
if(MPI_CXX_FOUND)  # LAMMPSConfig.cmake requires MPI
  find_package(LAMMPS QUIET CONFIG)
endif()
if(NOT LAMMPS_FOUND OR NOT MPI_CXX_FOUND)
  set(CRUMBLE_HAVE_LAMMPS OFF PARENT_SCOPE)
  message(STATUS "liblammps-dev or MPI not found: crumble-lmp and its tests are not built")
  return()
endif()
set(CRUMBLE_HAVE_LAMMPS ON PARENT_SCOPE)
# The style reads the law from src/contact's headers only (no crumble library).
add_library(crumble_pair_lammps STATIC pair_crumble.cpp)
target_include_directories(crumble_pair_lammps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_compile_options(crumble_pair_lammps PRIVATE -Wall -Wextra ${CRUMBLE_FAST_FLAGS})
target_link_libraries(crumble_pair_lammps PUBLIC LAMMPS::lammps fmt::fmt MPI::MPI_CXX)
add_executable(crumble-lmp crumble_lmp.cpp)
target_link_libraries(crumble-lmp PRIVATE crumble_pair_lammps)
