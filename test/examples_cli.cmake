# The programs that prove the design from outside the library
# (examples/rd_exact_kernel.cpp, examples/rd_counting_policy.cpp): each
# meshes femur through the caller's own traits or policy, exits 1 unless
# the mesh is valid, kept the surface and the caller's code was called.
add_test(NAME example.rd_exact_kernel.femur
  COMMAND $<TARGET_FILE:rd_exact_kernel> ${RD_DATA_DIR}/meshes/femur.off 10)
set_tests_properties(example.rd_exact_kernel.femur PROPERTIES
  PASS_REGULAR_EXPRESSION "while meshing: orientation [1-9][0-9]*, in-sphere [1-9][0-9]*.*valid mesh +yes")
add_test(NAME example.rd_counting_policy.femur
  COMMAND $<TARGET_FILE:rd_counting_policy> ${RD_DATA_DIR}/meshes/femur.off 20)
set_tests_properties(example.rd_counting_policy.femur PROPERTIES
  PASS_REGULAR_EXPRESSION "orientation calls [1-9][0-9]* .*valid mesh +yes")
# A domain given by a function only (an implicit ellipsoid), no surface mesh:
# Space-Disassembling through Implicit_inside_oracle_3 (examples/rd_implicit_oracle.cpp).
add_test(NAME example.rd_implicit_oracle.ellipsoid
  COMMAND $<TARGET_FILE:rd_implicit_oracle> 20)
set_tests_properties(example.rd_implicit_oracle.ellipsoid PROPERTIES
  PASS_REGULAR_EXPRESSION "by bisection.*valid mesh +yes.*boundary self-intersections \\(exact\\) +0")
