cmake_minimum_required(VERSION 3.22)
project(crumble VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CRUMBLE_NATIVE "Tune for the build machine (-march=native)" ON)
option(CRUMBLE_MPI "Build MPI support for sweeps" ON)
option(CRUMBLE_TESTS "Build tests" ON)
option(CRUMBLE_BENCH "Build Google Benchmark targets" ON)
option(CRUMBLE_PYTHON_MODULE "Build the Python module (pybind11) when pybind11 is found" ON)
set(CRUMBLE_PYTHON "/usr/bin/python3" CACHE FILEPATH "python3 with Debian's modules: the Python module and pytest tests")
option(CRUMBLE_FUZZ "Build the libFuzzer targets (clang; preset fuzz)" OFF)

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)  # checkpoint checksums
# voro++ (Debian voro++-dev, no pkg-config file): the radical tessellation of the packing
# measures (analysis/tessellation.cpp). The shared library, so the Python module links it.
find_path(VORO_INCLUDE_DIR voro++/voro++.hh REQUIRED)
find_library(VORO_LIBRARY NAMES libvoro++.so voro++ REQUIRED)
add_library(voro::voro UNKNOWN IMPORTED)
set_target_properties(voro::voro PROPERTIES IMPORTED_LOCATION ${VORO_LIBRARY} INTERFACE_INCLUDE_DIRECTORIES ${VORO_INCLUDE_DIR})
if(CRUMBLE_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

# -fno-math-errno lets sqrt vectorize (docs/performance.md); no -ffast-math:
# results must stay IEEE-reproducible across thread counts.
set(CRUMBLE_FAST_FLAGS -fno-math-errno -fno-trapping-math)
if(CRUMBLE_NATIVE)
  list(APPEND CRUMBLE_FAST_FLAGS -march=native)
endif()

# Without CRUMBLE_NATIVE the build runs on any x86-64 CPU: the pair loop is compiled
# for AVX2 + FMA and for AVX-512 as well, and the widest the CPU has is picked at run
# time (contact/pair_block.hpp).
if(NOT CRUMBLE_NATIVE)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/contact/pair_block_avx2.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64-v3")
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/contact/pair_block_avx512.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64-v4")
endif()

file(GLOB_RECURSE CRUMBLE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
list(FILTER CRUMBLE_SOURCES EXCLUDE REGEX ".*/src/app/main\\.cpp$")
add_library(crumble_lib STATIC ${CRUMBLE_SOURCES})
target_include_directories(crumble_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_options(crumble_lib PUBLIC -Wall -Wextra ${CRUMBLE_FAST_FLAGS})
target_link_libraries(crumble_lib PUBLIC OpenMP::OpenMP_CXX fmt::fmt tomlplusplus::tomlplusplus CLI11::CLI11 PkgConfig::CAIRO PkgConfig::XXHASH
                      voro::voro)
target_compile_definitions(crumble_lib PUBLIC CRUMBLE_VERSION="${PROJECT_VERSION}" CRUMBLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The git commit, written at build time (only when it changes): crumble::build_commit(),
# and version.txt, the package version cpack reads.
set(CRUMBLE_VERSION_CPP ${CMAKE_BINARY_DIR}/generated/version.cpp)
add_custom_target(crumble_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT_CPP=${CRUMBLE_VERSION_CPP} -DOUT_TXT=${CMAKE_BINARY_DIR}/version.txt
          -P ${PROJECT_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${CRUMBLE_VERSION_CPP} ${CMAKE_BINARY_DIR}/version.txt
  COMMENT "crumble version and git commit")
target_sources(crumble_lib PRIVATE ${CRUMBLE_VERSION_CPP})
add_dependencies(crumble_lib crumble_version)
if(MPI_CXX_FOUND)
  target_link_libraries(crumble_lib PUBLIC MPI::MPI_CXX)
  target_compile_definitions(crumble_lib PUBLIC CRUMBLE_HAVE_MPI=1)
endif()

if(CRUMBLE_PYTHON_MODULE)
  # The Python module links the library into a shared object.
  set_target_properties(crumble_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(crumble_lib PRIVATE -fno-semantic-interposition)
endif()

add_executable(crumble src/app/main.cpp)
target_link_libraries(crumble PRIVATE crumble_lib)

option(CRUMBLE_LAMMPS "Build pair_style crumble and crumble-lmp when liblammps-dev is found" ON)
set(CRUMBLE_HAVE_LAMMPS OFF)
if(CRUMBLE_LAMMPS)
  add_subdirectory(lammps)
endif()

set(CRUMBLE_PYMODULE OFF)
if(CRUMBLE_PYTHON_MODULE)
  add_subdirectory(python)
endif()
include(cmake/install.cmake)
if(CRUMBLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CRUMBLE_BENCH)
  add_subdirectory(bench)
endif()
if(CRUMBLE_FUZZ)
  add_subdirectory(fuzz)
endif()
