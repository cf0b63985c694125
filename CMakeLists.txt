cmake_minimum_required(VERSION 3.25)
# C as well as CXX: Debian's VTK is built with MPI, and FindMPI's C component
# (which VTK's targets pull in) needs a C compiler.
project(DieFill VERSION 0.1.0 DESCRIPTION "Die filling of metal powder: DEM and CFD side by side" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DIEFILL_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(DIEFILL_BUILD_TESTS "Build the tests" ON)
option(DIEFILL_BUILD_BENCH "Build the benchmarks" ON)
option(DIEFILL_FUZZ "Build the libFuzzer targets (clang only; scripts/fuzz)" OFF)

add_library(diefill_warnings INTERFACE)
target_compile_options(diefill_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow $<$<BOOL:${DIEFILL_WERROR}>:-Werror>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# A die outline from a drawing: dxflib (DXF) and tinyxml2 (SVG's XML).
find_package(PkgConfig REQUIRED)
pkg_check_modules(dxflib REQUIRED IMPORTED_TARGET dxflib)
find_package(tinyxml2 REQUIRED)
# The serial HDF5, the one VTK links, even where an MPI build is also installed.
set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 REQUIRED COMPONENTS C)
if(HDF5_IS_PARALLEL)
  message(FATAL_ERROR "Found a parallel HDF5 (${HDF5_C_LIBRARIES}); DieFill links the serial one (libhdf5-dev).")
endif()

# VTK: vtkOpenFOAMReader (IOGeometry) and ParaView files (IOXML) for compare.
# Debian's VTK is built with MPI, so its targets need MPI's C component.
find_package(MPI REQUIRED COMPONENTS C)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOGeometry IOXML IOParallel ParallelCore)

if(DIEFILL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

add_subdirectory(io)
add_subdirectory(geometry)
add_subdirectory(cfd_cases)
add_subdirectory(dem)
add_subdirectory(dem/io)
add_subdirectory(engines)
add_subdirectory(calibrate)
add_subdirectory(compare)
add_subdirectory(pipeline)
add_subdirectory(cli)
if(DIEFILL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(DIEFILL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(DIEFILL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# Installed like a Debian tool: PREFIX/bin/diefill, and under PREFIX/share/diefill
# the plot scripts and report generator it runs (cli/data_dir.cpp) and the studies.
include(GNUInstallDirs)
install(TARGETS diefill RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY scripts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/diefill/scripts
        FILES_MATCHING PATTERN "*.py")
install(DIRECTORY report/ DESTINATION ${CMAKE_INSTALL_DATADIR}/diefill/report
        FILES_MATCHING PATTERN "*.py" PATTERN "*.html")
install(DIRECTORY studies/ DESTINATION ${CMAKE_INSTALL_DATADIR}/diefill/studies)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

# `cpack -G DEB` in the build folder: a .deb whose library dependencies
# dpkg-shlibdeps finds; the plots need Debian's Python packages, the CFD OpenFOAM.
set(CPACK_PACKAGE_NAME diefill)
set(CPACK_PACKAGE_CONTACT "DieFill developers <diefill@localhost>")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3-matplotlib, python3-h5py, python3-numpy")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "openfoam, openmpi-bin")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
include(CPack)
