# The tools' meshers, compiled once (cli_meshers.h): two units, so that the
# revised mesher's 12 policy combinations compile beside the rest; the input
# check is rd_read_surface (CMakeLists.txt).
add_library(rd_cli STATIC cli/mesh_revised.cpp cli/measure_and_mesh.cpp)
target_link_libraries(rd_cli PUBLIC RevisedDelaunay::RevisedDelaunay rd_read_surface)
target_compile_options(rd_cli PRIVATE ${RD_WARNINGS})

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
# user's) are not timed by anything: -O1 compiles them faster (rd_counting_policy
# in 83 s instead of 114 s at -O2, session 20); each runs once in ctest.
foreach(name rd_counting_policy rd_exact_kernel rd_implicit_oracle)
  target_compile_options(${name} PRIVATE -O1)
endforeach()
# At -O1 GCC reports two known false positives of -Wmaybe-uninitialized from
# inlined CGAL and Boost code: the one rd_exact_kernel.cpp's pragma names
# (CGAL's Epic_converter), and boost::optional in the Lindstrom-Turk placement
# of the surface simplification (rd_counting_policy).
foreach(name rd_counting_policy rd_exact_kernel)
  target_compile_options(${name} PRIVATE -Wno-maybe-uninitialized)
endforeach()
foreach(name rd_mesh rd_compare rd_corpus rd_segment rd_simulate rd_robustness rd_counting_policy rd_exact_kernel)
  target_link_libraries(${name} PRIVATE rd_cli)
endforeach()
if(TARGET RevisedDelaunay::NIfTI)
  target_link_libraries(rd_mesh PRIVATE RevisedDelaunay::NIfTI)
endif()
