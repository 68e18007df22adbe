# Command-line tools and CGAL-style snippets; each .cpp is one executable.
file(GLOB RD_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${RD_EXAMPLE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  set_property(GLOBAL APPEND PROPERTY RD_CHECK_TARGETS ${name})
  target_link_libraries(${name} PRIVATE RevisedDelaunay::RevisedDelaunay)
  target_compile_options(${name} PRIVATE ${RD_WARNINGS})
  target_compile_definitions(${name} PRIVATE RD_DATA_DIR="${RD_DATA_DIR}")
endforeach()
# The snippets that show the design (a policy, a kernel, an oracle of the
# user's) are not timed by anything: -O2 compiles them faster (test/CMakeLists.txt).
foreach(name rd_counting_policy rd_exact_kernel rd_implicit_oracle)
  target_compile_options(${name} PRIVATE -O2)
endforeach()
if(TARGET RevisedDelaunay::NIfTI)
  target_link_libraries(rd_mesh PRIVATE RevisedDelaunay::NIfTI)
endif()
