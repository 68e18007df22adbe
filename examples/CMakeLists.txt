# Command-line tools and CGAL-style snippets; each .cpp is one executable.
file(GLOB RD_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${RD_EXAMPLE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE RevisedDelaunay::RevisedDelaunay)
  target_compile_options(${name} PRIVATE ${RD_WARNINGS})
  target_compile_definitions(${name} PRIVATE RD_DATA_DIR="${RD_DATA_DIR}")
endforeach()
