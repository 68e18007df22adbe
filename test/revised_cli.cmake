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
add_test(NAME cli.rd_mesh.revised.bad_push_check
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:rd_mesh>|${RD_DATA_DIR}/meshes/sphere.off|--push-check|maybe"
          -DMESSAGE=unknown\ push-check\ 'maybe' -DEXIT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
add_test(NAME cli.rd_mesh.revised.bad_lattice
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:rd_mesh>|${RD_DATA_DIR}/meshes/sphere.off|--algorithm|revised|--lattice|hex"
          -DMESSAGE=unknown\ lattice -DEXIT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)

# --algorithm all: three columns, each a valid mesh, exit 0.
add_test(NAME cli.rd_mesh.all_three_valid
  COMMAND /usr/bin/python3 -c "import json,subprocess,sys; p=subprocess.run([sys.argv[1],sys.argv[2],'--algorithm','all','--granularity','10','--report','json','--quiet'],capture_output=True,text=True); assert p.returncode==0, p.stderr; r=json.loads(p.stdout)['reports']; names=[x['name'] for x in r]; assert names==['space','traditional','revised'], names; assert all(x['validity']['valid'] for x in r), r"
          $<TARGET_FILE:rd_mesh> ${RD_DATA_DIR}/meshes/sphere.off)

# A run that loses surface facets (recovery off: the paper's centroid cut
# alone) fails: exit 1, the first missing facets named, how many were
# missing before the cut, no file written;
# --allow-missing-facets writes it with a warning (homer: the cut then
# happens to give a valid mesh, as in issue 13).
add_test(NAME cli.rd_mesh.missing_facets_fail
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:rd_mesh>|${RD_DATA_DIR}/meshes/femur.off|--algorithm|revised|--recovery|off|--granularity|20|--output|${rd_rev_out}/lost.mesh"
          "-DMESSAGE=revised mesher failed: the surface was not kept: [0-9]+ of [0-9]+ facets missing \\(first: facet [0-9]+ \\(vertices [0-9]+ [0-9]+ [0-9]+\\).* \\(boundary recovery off: [0-9]+ missing before the cut\\)"
          -DOUTPUT=${rd_rev_out}/lost.mesh -DEXIT=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
add_test(NAME cli.rd_mesh.allow_missing_facets
  COMMAND /usr/bin/python3 -c "import os,subprocess,sys; out=sys.argv[2]; os.path.exists(out) and os.remove(out); p=subprocess.run([sys.argv[1],sys.argv[3],'--algorithm','revised','--recovery','off','--granularity','20','--allow-missing-facets','--output',out,'--quiet'],capture_output=True,text=True); assert p.returncode==0, p.stderr; assert 'warning: revised mesher failed: the surface was not kept' in p.stderr, p.stderr; assert os.path.getsize(out)>0"
          $<TARGET_FILE:rd_mesh> ${rd_rev_out}/allowed.mesh ${RD_DATA_DIR}/meshes/homer.off)
add_test(NAME cli.rd_mesh.all_exits_nonzero_on_a_failed_column
  COMMAND /usr/bin/python3 -c "import subprocess,sys; p=subprocess.run([sys.argv[1],sys.argv[2],'--algorithm','all','--recovery','off','--granularity','20','--quiet'],capture_output=True,text=True); assert p.returncode==1, p.returncode; assert 'revised (FAILED)' in p.stdout, p.stdout; assert 'error: revised mesher failed' in p.stderr, p.stderr"
          $<TARGET_FILE:rd_mesh> ${RD_DATA_DIR}/meshes/femur.off)
