# Command-line test of rd_compare (the paper's Table 1 against Mesh_3, TetGen
# and Gmsh). Included by test/CMakeLists.txt to add the tests; run with -P by
# those tests to do one check (CMAKE_SCRIPT_MODE_FILE is set then).
if(CMAKE_SCRIPT_MODE_FILE)
  # -DRD_COMPARE=exe -DINPUT=surface -DOUT=dir -DPYTHON=python3 -DCHECKER=script
  # [-DEXTRA=a|b] [-DEXPECT=args of the checker, '|'-separated]
  string(REPLACE "|" ";" EXTRA "${EXTRA}")
  string(REPLACE "|" ";" EXPECT "${EXPECT}")
  file(REMOVE ${OUT}/table.md ${OUT}/table.csv)
  execute_process(COMMAND ${RD_COMPARE} --granularity 8 --quiet --csv ${OUT}/table.csv ${EXTRA} ${INPUT}
                  OUTPUT_FILE ${OUT}/table.md ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "rd_compare exited with ${rc}:\n${err}")
  endif()
  execute_process(COMMAND ${PYTHON} ${CHECKER} ${OUT}/table.md ${OUT}/table.csv ${EXPECT}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the table does not check:\n${out}${err}")
  endif()
  message(STATUS "${out}")
  return()
endif()

if(NOT TARGET rd_compare)
  return()
endif()
if(EXISTS /usr/bin/python3)
  set(rd_compare_python /usr/bin/python3)
else()
  find_program(rd_compare_python python3)
endif()
set(rd_compare_out ${CMAKE_CURRENT_BINARY_DIR}/compare_cli_out)
file(MAKE_DIRECTORY ${rd_compare_out}/all ${rd_compare_out}/absent)

if(rd_compare_python)
  # Every row and column, numbers where a mesher ran, the CSV parses and
  # agrees with the table; TetGen -pY and Gmsh keep every input facet.
  add_test(NAME cli.rd_compare.sphere
    COMMAND ${CMAKE_COMMAND} -DRD_COMPARE=$<TARGET_FILE:rd_compare> -DINPUT=${RD_DATA_DIR}/meshes/sphere.off
            -DOUT=${rd_compare_out}/all -DPYTHON=${rd_compare_python}
            -DCHECKER=${CMAKE_CURRENT_SOURCE_DIR}/compare_cli_check.py -DEXPECT=--peers-installed
            -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_cli.cmake)
  # Programs that are not there are reported as absent, programs that fail
  # as failed, in their columns; neither is fatal.
  add_test(NAME cli.rd_compare.absent_and_failing_peers
    COMMAND ${CMAKE_COMMAND} -DRD_COMPARE=$<TARGET_FILE:rd_compare> -DINPUT=${RD_DATA_DIR}/meshes/sphere.off
            -DOUT=${rd_compare_out}/absent -DPYTHON=${rd_compare_python}
            -DCHECKER=${CMAKE_CURRENT_SOURCE_DIR}/compare_cli_check.py
            "-DEXTRA=--tetgen|/bin/false|--gmsh|/nonexistent/gmsh"
            "-DEXPECT=--failed|TetGen -pY,TetGen -pq1.414|--absent|Gmsh"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_cli.cmake)
  set_tests_properties(cli.rd_compare.sphere cli.rd_compare.absent_and_failing_peers PROPERTIES TIMEOUT 120)
endif()

# A bad input: non-zero exit, a message naming the problem, no CSV.
add_test(NAME cli.rd_compare.open_surface
  COMMAND ${CMAKE_COMMAND}
          "-DCOMMAND=$<TARGET_FILE:rd_compare>|--quiet|--csv|${rd_compare_out}/open.csv|${CMAKE_CURRENT_SOURCE_DIR}/data/open_cube.off"
          "-DMESSAGE=open_cube.off: .*not closed" -DOUTPUT=${rd_compare_out}/open.csv -DEXIT=1
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
