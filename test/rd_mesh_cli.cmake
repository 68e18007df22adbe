# Command-line tests of rd_mesh: bad inputs fail cleanly, every output format
# reads back in meshio with the report's counts.
set(rd_cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
file(MAKE_DIRECTORY ${rd_cli_out})

# A failure: exit code `code` (1: bad input or a failed mesh, 2: usage),
# stderr matching `message`, no output file.
function(rd_mesh_expect_failure_code name code message)
  set(out ${rd_cli_out}/${name}.mesh)
  string(REPLACE ";" "|" args "${ARGN}")
  add_test(NAME cli.rd_mesh.${name}
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:rd_mesh>|${args}|--output|${out}"
            -DMESSAGE=${message} -DOUTPUT=${out} -DEXIT=${code} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
endfunction()
function(rd_mesh_expect_failure name message)
  rd_mesh_expect_failure_code(${name} 1 ${message} ${ARGN})
endfunction()

set(d ${CMAKE_CURRENT_SOURCE_DIR}/data)
rd_mesh_expect_failure(open_surface "not closed.*border edges.*hole" ${RD_DATA_DIR}/meshes/head.off)
rd_mesh_expect_failure(self_intersecting "self-intersect" ${d}/self_intersecting.off)
rd_mesh_expect_failure(empty_file "empty" ${d}/empty.off)
rd_mesh_expect_failure(garbage "unreadable|cannot read|could not read" ${d}/garbage.off)
rd_mesh_expect_failure(missing_file "does not exist|missing|no such file" ${d}/no_such_file.off)
rd_mesh_expect_failure(nan_coordinates "non-finite|NaN|nan" ${d}/nan_coordinate.off)
rd_mesh_expect_failure(unknown_format "unknown format" ${d}/cube.xyz)
rd_mesh_expect_failure(non_manifold "non-manifold" ${d}/nonmanifold_edge.off)
rd_mesh_expect_failure(granularity_zero "granularity 0 is out of range" ${d}/cube.off --granularity 0)
rd_mesh_expect_failure(granularity_huge "granularity 5000 is out of range" ${d}/cube.off --granularity 5000)
rd_mesh_expect_failure_code(granularity_not_a_number 2 "expects an integer" ${d}/cube.off --granularity ten)
rd_mesh_expect_failure_code(unknown_algorithm 2 "unknown algorithm" ${d}/cube.off --algorithm frontal)
# Coordinates the arithmetic cannot carry: refused with the range, every mesher.
foreach(algorithm revised space traditional)
  rd_mesh_expect_failure(huge_coordinates_${algorithm}
    "out of the supported coordinate range: a coordinate of magnitude 1e\\+200 exceeds 1e\\+50"
    ${d}/tet_1e200.off --algorithm ${algorithm})
  rd_mesh_expect_failure(tiny_coordinates_${algorithm}
    "out of the supported coordinate range: its bounding box's longest side 1e-200 is below 1e-50"
    ${d}/tet_1e-200.off --algorithm ${algorithm})
endforeach()
# Image-only options given with a surface are refused, not ignored.
rd_mesh_expect_failure(segmentation_on_a_surface "--segmentation and --seed-point apply to images only.*is a surface"
                       ${d}/cube.off --segmentation marching)
rd_mesh_expect_failure(threshold_on_a_surface "apply to images only" ${d}/cube.off --threshold 2)
rd_mesh_expect_failure_code(remesh_iterations_zero 2 "--remesh-iterations must be in" ${d}/cube.off --algorithm revised
                       --surface remesh --remesh-iterations 0)

add_test(NAME cli.rd_mesh.unknown_option_prints_usage
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:rd_mesh>|${d}/cube.off|--frobnicate"
          -DMESSAGE=unknown\ option.*usage: -DEXIT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
add_test(NAME cli.rd_mesh.unknown_output_format
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:rd_mesh>|${d}/cube.off|--output|${rd_cli_out}/x.stl"
          -DMESSAGE=unknown\ output\ format -DOUTPUT=${rd_cli_out}/x.stl -DEXIT=1
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
add_test(NAME cli.rd_mesh.output_directory_missing
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:rd_mesh>|${d}/cube.off|--output|${rd_cli_out}/no/such/dir/x.mesh"
          -DMESSAGE=no/such/dir -DEXIT=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)

# head.off has three holes: accepted with --repair, and says what it changed.
add_test(NAME cli.rd_mesh.repair_head
  COMMAND $<TARGET_FILE:rd_mesh> ${RD_DATA_DIR}/meshes/head.off --repair --granularity 10 --report json)
set_tests_properties(cli.rd_mesh.repair_head PROPERTIES PASS_REGULAR_EXPRESSION "\"valid\": true")

# Every format, read back by meshio (Debian's python3-meshio, /usr/bin/python3).
add_test(NAME cli.rd_mesh.formats_in_meshio
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_formats.py $<TARGET_FILE:rd_mesh>
          ${RD_DATA_DIR}/meshes/femur.off ${rd_cli_out})

# JSON report parses and says the mesh is valid.
add_test(NAME cli.rd_mesh.json_report
  COMMAND /usr/bin/python3 -c "import json,subprocess,sys; r=json.loads(subprocess.run([sys.argv[1],sys.argv[2],'--report','json','--quiet'],capture_output=True,check=True,text=True).stdout)['reports'][0]; assert r['validity']['valid'] and r['mesh']['output_tets']>0, r"
          $<TARGET_FILE:rd_mesh> ${RD_DATA_DIR}/meshes/sphere.off)

# --report none: no report on stdout, the mesh written, read back by meshio.
add_test(NAME cli.rd_mesh.report_none
  COMMAND /usr/bin/python3 -c "import subprocess,sys,meshio; p=subprocess.run([sys.argv[1],sys.argv[2],'--algorithm','revised','--granularity','10','--report','none','--quiet','--output',sys.argv[3]],capture_output=True,text=True); assert p.returncode==0 and p.stdout=='', (p.returncode,p.stdout,p.stderr); m=meshio.read(sys.argv[3]); assert len(m.cells_dict['tetra'])>0"
          $<TARGET_FILE:rd_mesh> ${RD_DATA_DIR}/meshes/sphere.off ${rd_cli_out}/report_none.mesh)
