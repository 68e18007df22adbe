find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test_*.cpp (one translation unit each: CGAL compiles
# slowly). Release optimisation with assertions on (-UNDEBUG after -DNDEBUG).
file(GLOB RD_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${RD_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  set_property(GLOBAL APPEND PROPERTY RD_CHECK_TARGETS ${name})
  target_link_libraries(${name} PRIVATE RevisedDelaunay::RevisedDelaunay GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${RD_WARNINGS} -UNDEBUG)
  target_compile_definitions(${name} PRIVATE
    RD_DATA_DIR="${RD_DATA_DIR}"
    RD_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    RD_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()

# Command-line and packaging tests (scripts, meshio, find_package consumer).
file(GLOB RD_TEST_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${RD_TEST_SCRIPTS})
  include(${f})
endforeach()
