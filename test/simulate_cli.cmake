# Command-line tests of rd_simulate (issue #16): the library's revised mesh
# and meshio's encodings of it (simulate_cli_check.py), and bad input.
if(NOT TARGET rd_simulate)
  return()
endif()
set(rd_simulate_out ${CMAKE_CURRENT_BINARY_DIR}/simulate_cli_out)
file(MAKE_DIRECTORY ${rd_simulate_out})

add_test(NAME cli.rd_simulate.revised_sphere_and_meshio
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/simulate_cli_check.py $<TARGET_FILE:rd_mesh>
          $<TARGET_FILE:rd_simulate> ${RD_DATA_DIR}/meshes/sphere.off ${rd_simulate_out})
set_tests_properties(cli.rd_simulate.revised_sphere_and_meshio PROPERTIES TIMEOUT 300
  PASS_REGULAR_EXPRESSION "meshio encodings agree")

# Bad input: exit 2 and a message that says what is wrong.
add_test(NAME cli.rd_simulate.missing_file
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:rd_simulate>|${rd_simulate_out}/absent.vtu"
          "-DMESSAGE=rd_simulate: error: .*absent.vtu: cannot open the file" -DEXIT=2
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
add_test(NAME cli.rd_simulate.unknown_format
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:rd_simulate>|${RD_DATA_DIR}/meshes/sphere.off"
          "-DMESSAGE=rd_simulate: error: .*sphere.off: unknown mesh format '.off'" -DEXIT=2
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
add_test(NAME cli.rd_simulate.bad_material
  COMMAND ${CMAKE_COMMAND}
          "-DCOMMAND=$<TARGET_FILE:rd_simulate>|${rd_simulate_out}/revised.mesh|--material|3000,0.5,1000"
          "-DMESSAGE=rd_simulate: error: Poisson's ratio must be in \\(-1, 0.5\\), got 0.5" -DEXIT=2
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
set_tests_properties(cli.rd_simulate.bad_material PROPERTIES DEPENDS cli.rd_simulate.revised_sphere_and_meshio)
add_test(NAME cli.rd_simulate.material_syntax
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:rd_simulate>|x.mesh|--material|3000,0.45"
          "-DMESSAGE=rd_simulate: --material expects E,nu,rho \\(three numbers\\), got '3000,0.45'" -DEXIT=2
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)

# The co-rotational FEM demonstration (examples/rd_corotational_fem.cpp) on
# the revised sphere: it runs, the pulled top rises, no tet ends inverted,
# and the VTU series is written.
if(TARGET rd_corotational_fem)
  add_test(NAME cli.rd_corotational_fem.sphere
    COMMAND /usr/bin/python3 -c "import subprocess,sys,os,re,meshio; d=sys.argv[2]; p=subprocess.run([sys.argv[1],sys.argv[3],'--frames','20','--output',d,'--quiet'],capture_output=True,text=True); assert p.returncode==0, p.stderr; out=p.stdout; lift=float(re.search(r'largest lift of the pulled vertices \\(m\\) \\| ([0-9.e+-]+)',out).group(1)); assert lift>0, out; assert '| tets inverted at the end | 0 |' in out, out; assert os.path.exists(os.path.join(d,'series.pvd')); m=meshio.read(os.path.join(d,'frame_19.vtu')); assert len(m.cells_dict['tetra'])>0; print(out)"
            $<TARGET_FILE:rd_corotational_fem> ${rd_simulate_out}/fem_series ${rd_simulate_out}/revised.mesh)
  set_tests_properties(cli.rd_corotational_fem.sphere PROPERTIES DEPENDS cli.rd_simulate.revised_sphere_and_meshio
    PASS_REGULAR_EXPRESSION "frames per second")
endif()
