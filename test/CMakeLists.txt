find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test_*.cpp (one translation unit each: CGAL compiles
# slowly). Release optimisation with assertions on (-UNDEBUG after -DNDEBUG),
# at -O2 rather than the build type's -O3: the same code checked, and a test
# unit compiles in 125 s instead of 152 s (test_revised_delaunay, session 19:
# its flags.make compile line with -O2, then -O3, both at once on 2 cores),
# which the suite's 20-minute budget needs; the tools the tests run stay -O3.
# The image segmentation, compiled once for every unit (test_support.h),
# with the units' flags; the input check is rd_read_surface (CMakeLists.txt).
set(RD_TEST_DEFINITIONS
  RD_DATA_DIR="${RD_DATA_DIR}"
  RD_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  RD_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_library(rd_test_support STATIC support/surface_input.cpp)
target_link_libraries(rd_test_support PUBLIC RevisedDelaunay::RevisedDelaunay rd_read_surface)
target_compile_options(rd_test_support PRIVATE ${RD_WARNINGS} -UNDEBUG -O2)
target_compile_definitions(rd_test_support PRIVATE ${RD_TEST_DEFINITIONS})
file(GLOB RD_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${RD_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  set_property(GLOBAL APPEND PROPERTY RD_CHECK_TARGETS ${name})
  target_link_libraries(${name} PRIVATE rd_test_support RevisedDelaunay::RevisedDelaunay GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${RD_WARNINGS} -UNDEBUG -O2)
  target_compile_definitions(${name} PRIVATE ${RD_TEST_DEFINITIONS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()

# Command-line and packaging tests (scripts, meshio, find_package consumer).
file(GLOB RD_TEST_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${RD_TEST_SCRIPTS})
  include(${f})
endforeach()

# A fresh build has no timing data, so ctest would start these, the longest,
# in declaration order, after the unit tests, and finish on one of them with
# the other core idle. Their cost (seconds, measured in session 19) makes
# ctest start them first.
set(RD_TEST_COSTS corpus.tiny 98 corpus.round 74 corpus.cad 57 corpus.small 41 corpus.cad_flat_quads 25
                  corpus.cad_planar_fans 18 cli.rd_simulate.revised_pushes_come_back 15 corpus.cad_flipnm 14
                  corpus.cad_surface_points 35)
list(LENGTH RD_TEST_COSTS rd_n)
math(EXPR rd_last "${rd_n} - 1")
foreach(i RANGE 0 ${rd_last} 2)
  math(EXPR j "${i} + 1")
  list(GET RD_TEST_COSTS ${i} rd_test)
  list(GET RD_TEST_COSTS ${j} rd_cost)
  if(TEST ${rd_test})
    set_tests_properties(${rd_test} PROPERTIES COST ${rd_cost})
  endif()
endforeach()
