cmake_minimum_required(VERSION 3.16)
project(RevisedDelaunay VERSION 0.1.0 LANGUAGES CXX)

# Release by default: CGAL is unusably slow in Debug. Tests re-enable
# assertions themselves (test/CMakeLists.txt).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RD_BUILD_TESTS "Build the tests" ON)
option(RD_BUILD_EXAMPLES "Build the examples and command-line tools" ON)
option(RD_BUILD_BENCHMARKS "Build the Google Benchmark suite (if found)" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(CGAL 5.5 REQUIRED COMPONENTS ImageIO)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# --- the header-only library ------------------------------------------------
add_library(RevisedDelaunay INTERFACE)
add_library(RevisedDelaunay::RevisedDelaunay ALIAS RevisedDelaunay)
target_include_directories(RevisedDelaunay INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(RevisedDelaunay INTERFACE cxx_std_17)
target_link_libraries(RevisedDelaunay INTERFACE CGAL::CGAL Eigen3::Eigen)
# Image input (read_image.h): CGAL::Image_3 reads .inr.gz through zlib.
target_link_libraries(RevisedDelaunay INTERFACE CGAL::CGAL_ImageIO)

# Optional NIfTI-1 input (read_nifti.h), from Debian's libnifti2-dev. Its CMake
# package config is broken on Debian 12 (it points at missing tools), so the
# libraries are found by hand. Programs that want NIfTI link RevisedDelaunay::NIfTI.
option(RD_WITH_NIFTI "Provide RevisedDelaunay::NIfTI when niftiio is found" ON)
if(RD_WITH_NIFTI)
  find_path(RD_NIFTI_INCLUDE_DIR nifti1_io.h PATH_SUFFIXES nifti)
  find_library(RD_NIFTIIO_LIBRARY niftiio)
  find_library(RD_ZNZ_LIBRARY znz)
  find_package(ZLIB)
  if(RD_NIFTI_INCLUDE_DIR AND RD_NIFTIIO_LIBRARY AND RD_ZNZ_LIBRARY AND ZLIB_FOUND)
    add_library(RevisedDelaunay_NIfTI INTERFACE)
    add_library(RevisedDelaunay::NIfTI ALIAS RevisedDelaunay_NIfTI)
    target_include_directories(RevisedDelaunay_NIfTI INTERFACE ${RD_NIFTI_INCLUDE_DIR})
    target_link_libraries(RevisedDelaunay_NIfTI INTERFACE RevisedDelaunay ${RD_NIFTIIO_LIBRARY} ${RD_ZNZ_LIBRARY} ZLIB::ZLIB m)
    target_compile_definitions(RevisedDelaunay_NIfTI INTERFACE REVISED_DELAUNAY_HAS_NIFTI=1)
    message(STATUS "NIfTI support: ${RD_NIFTIIO_LIBRARY}")
  else()
    message(STATUS "niftiio not found (apt install libnifti2-dev): no NIfTI support")
  endif()
endif()
target_compile_definitions(RevisedDelaunay INTERFACE CGAL_EIGEN3_ENABLED)

# Simulation fitness (compute_simulation_fitness_3.h): Spectra's sparse
# eigensolvers (Debian's libspectra-dev, header-only, on Eigen).
find_package(spectra 1.0 CONFIG REQUIRED)
target_link_libraries(RevisedDelaunay INTERFACE Spectra::Spectra)
# Compressed VTU input (read_mesh.h): zlib, which CGAL's ImageIO needs too.
find_package(ZLIB REQUIRED)
target_link_libraries(RevisedDelaunay INTERFACE ZLIB::ZLIB)
target_compile_definitions(RevisedDelaunay INTERFACE REVISED_DELAUNAY_HAS_ZLIB=1)

# Independent work on every core (issue #14) through CGAL's TBB support
# (Debian's libtbb-dev): CGAL_LINKED_WITH_TBB turns on the parallel loops of
# the library and CGAL's own (self-intersection checks). Without TBB the same
# code runs on one thread, with the same results.
option(RD_WITH_TBB "Run independent work on several threads with TBB when it is found" ON)
set(RD_HAS_TBB OFF)
if(RD_WITH_TBB)
  find_package(TBB QUIET)
  include(CGAL_TBB_support)
  if(TARGET CGAL::TBB_support)
    target_link_libraries(RevisedDelaunay INTERFACE CGAL::TBB_support)
    set(RD_HAS_TBB ON)
    message(STATUS "TBB support: on")
  else()
    message(STATUS "TBB not found (apt install libtbb-dev): one thread")
  endif()
endif()

# --- install and package config ---------------------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/RevisedDelaunay DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS RevisedDelaunay EXPORT RevisedDelaunayTargets)
install(EXPORT RevisedDelaunayTargets
  NAMESPACE RevisedDelaunay::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/RevisedDelaunay)
configure_package_config_file(cmake/RevisedDelaunayConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/RevisedDelaunayConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/RevisedDelaunay)
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/RevisedDelaunayConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/RevisedDelaunayConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/RevisedDelaunayConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/RevisedDelaunay)

# --- CGAL's sample data (Debian's libcgal-demo), unpacked once ------------------
set(RD_CGAL_DATA_ARCHIVE /usr/share/doc/libcgal-dev/data.tar.gz)
set(RD_DATA_DIR ${CMAKE_BINARY_DIR}/data)
set(RD_DATA_FILES data/meshes/femur.off data/meshes/sphere.off data/meshes/elephant.off
                  data/meshes/head.off data/meshes/ellipsoid.off data/meshes/blobby.off
                  data/images/liver.inr.gz)
# The whole of data/meshes (29 MB): the corpus test (test/corpus_cli.cmake,
# scripts/corpus) meshes every closed surface there.
set(rd_missing_data "")
foreach(f ${RD_DATA_FILES} data/meshes/turbine.off)
  if(NOT EXISTS ${CMAKE_BINARY_DIR}/${f})
    set(rd_missing_data data/meshes data/images/liver.inr.gz data/images/skull_2.9.inr)
  endif()
endforeach()
if(rd_missing_data)
  if(EXISTS ${RD_CGAL_DATA_ARCHIVE})
    execute_process(COMMAND ${CMAKE_COMMAND} -E tar xzf ${RD_CGAL_DATA_ARCHIVE} ${rd_missing_data}
                    WORKING_DIRECTORY ${CMAKE_BINARY_DIR} RESULT_VARIABLE rd_untar)
    if(NOT rd_untar EQUAL 0)
      message(WARNING "Could not unpack CGAL's sample data from ${RD_CGAL_DATA_ARCHIVE}")
    endif()
  else()
    message(WARNING "${RD_CGAL_DATA_ARCHIVE} not found: install libcgal-demo for the sample data")
  endif()
endif()

set(RD_WARNINGS -Wall -Wextra)

# The input check (cli_read_surface.h), compiled once for the tools and the
# tests: about 50 s of compiler time per unit that instantiates it. With
# assertions on (-UNDEBUG -O2), as the tests need; it is a few per cent of a
# tool's run.
if(RD_BUILD_EXAMPLES OR RD_BUILD_TESTS)
  add_library(rd_read_surface STATIC examples/cli/read_surface.cpp)
  target_link_libraries(rd_read_surface PUBLIC RevisedDelaunay::RevisedDelaunay)
  target_compile_options(rd_read_surface PRIVATE ${RD_WARNINGS} -UNDEBUG -O2)
endif()

if(RD_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(RD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(RD_BUILD_BENCHMARKS)
  add_subdirectory(benchmark)
endif()

# What ctest needs (tests and tools, not the benchmarks): `scripts/test`
# builds only this, `scripts/demo` builds everything.
get_property(rd_check_targets GLOBAL PROPERTY RD_CHECK_TARGETS)
add_custom_target(rd_checks)
if(rd_check_targets)
  add_dependencies(rd_checks ${rd_check_targets})
endif()
