# Command-line tests of rd_mesh --algorithm revised | traditional | all
# (options wired by the lead in examples/rd_mesh.cpp).
set(rd_rev_out ${CMAKE_CURRENT_BINARY_DIR}/revised_cli_out)
file(MAKE_DIRECTORY ${rd_rev_out})

foreach(input sphere elephant)
  foreach(g 10 20)
    add_test(NAME cli.rd_mesh.revised.${input}.g${g}
      COMMAND $<TARGET_FILE:rd_mesh> ${RD_DATA_DIR}/meshes/${input}.off --algorithm revised --surface none
              --granularity ${g} --report json --quiet --output ${rd_rev_out}/${input}_${g}.mesh)
    set_tests_properties(cli.rd_mesh.revised.${input}.g${g} PROPERTIES
      PASS_REGULAR_EXPRESSION "\"valid\": true")
  endforeach()
endforeach()

add_test(NAME cli.rd_mesh.revised.options
  COMMAND $<TARGET_FILE:rd_mesh> ${RD_DATA_DIR}/meshes/sphere.off --algorithm revised --lattice cubic
          --jitter 1e-4 --predicates inexact --location grid --visibility on --slivers off --quiet)
add_test(NAME cli.rd_mesh.traditional
  COMMAND $<TARGET_FILE:rd_mesh> ${RD_DATA_DIR}/meshes/sphere.off --algorithm traditional --quiet)
add_test(NAME cli.rd_mesh.all_three
  COMMAND $<TARGET_FILE:rd_mesh> ${RD_DATA_DIR}/meshes/sphere.off --algorithm all --granularity 10 --quiet)
set_tests_properties(cli.rd_mesh.all_three PROPERTIES PASS_REGULAR_EXPRESSION "revised")
add_test(NAME cli.rd_mesh.revised.bad_lattice
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:rd_mesh>|${RD_DATA_DIR}/meshes/sphere.off|--algorithm|revised|--lattice|hex"
          -DMESSAGE=unknown\ lattice -DEXIT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
