# Tests of rd_robustness (the robustness study tool) and of the Doxygen build.
#
# Included by test/CMakeLists.txt, it adds the tests. Run with
# `cmake -DRD_CHECK=<what> ... -P robustness_cli.cmake`, it is the test
# itself:
#   RD_CHECK=sweep:    run a tiny sweep, check the CSV's columns, that every
#                      exact-predicate run is ok, that every run has a row;
#   RD_CHECK=faults:   a crashing and a hanging child are recorded as crashed
#                      and timed_out while the tool goes on and exits 0;
#   RD_CHECK=doxygen:  doc/Doxyfile builds with an empty warning log.

set(rd_robustness_columns
  "input,predicates,visibility,location,jitter,seed,outcome,detail,points,inserted,duplicates,skipped,lost,missing,boundary_lost,tets,tets_inside,inverted,flat,non_conforming_faces,overshared_faces,hull_errors,overlap_volume,non_delaunay_faces,faces_checked,location_failures,invalid_cavities,empty_cavities,visibility_repairs,walk_fallbacks,filter_failures,time_s")

if(CMAKE_SCRIPT_MODE_FILE)
  # --- script mode: one check ---------------------------------------------------
  if(RD_CHECK STREQUAL "sweep" OR RD_CHECK STREQUAL "faults")
    file(REMOVE_RECURSE ${RD_OUT})
    if(RD_CHECK STREQUAL "sweep")
      set(args --quick --inputs grid,cospherical,coplanar,slivers,surface10 --jitters 0,1e-10,1e-4 --seeds 2)
    else()
      set(args --inputs grid --jitters 0,1e-10,1e-4 --seeds 1 --predicates exact --visibility off --location walk
               --time-limit 1 --inject-faults --quick)
    endif()
    execute_process(COMMAND ${RD_TOOL} ${args} --output-dir ${RD_OUT} --quiet
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "rd_robustness exited with ${rc}:\n${out}\n${err}")
    endif()
    file(STRINGS ${RD_OUT}/robustness.csv rows)
    list(GET rows 0 header)
    if(NOT header STREQUAL rd_robustness_columns)
      message(FATAL_ERROR "unexpected CSV columns:\n${header}\nexpected:\n${rd_robustness_columns}")
    endif()
    list(LENGTH rows n)
    math(EXPR runs "${n} - 1")
    set(exact_runs 0)
    set(exact_bad 0)
    set(inexact_runs 0)
    set(inexact_bad 0)
    set(outcomes "")
    foreach(row IN LISTS rows)
      if(row STREQUAL header)
        continue()
      endif()
      string(REPLACE "," ";" f "${row}")
      list(GET f 1 pred)
      list(GET f 6 outcome)
      list(APPEND outcomes ${outcome})
      if(pred STREQUAL "exact")
        math(EXPR exact_runs "${exact_runs} + 1")
        if(RD_CHECK STREQUAL "sweep" AND NOT outcome STREQUAL "ok")
          math(EXPR exact_bad "${exact_bad} + 1")
          message(SEND_ERROR "exact-predicate run not ok: ${row}")
        endif()
      else()
        math(EXPR inexact_runs "${inexact_runs} + 1")
        if(NOT outcome STREQUAL "ok")
          math(EXPR inexact_bad "${inexact_bad} + 1")
        endif()
      endif()
    endforeach()
    if(RD_CHECK STREQUAL "sweep")
      # 5 inputs x 2 seeds x 3 jitters x 8 policy combinations
      if(NOT runs EQUAL 240 OR NOT exact_runs EQUAL 120)
        message(FATAL_ERROR "expected 240 runs (120 exact), got ${runs} (${exact_runs} exact)")
      endif()
      # The classifier must see something: plain double predicates without
      # jitter on an exact grid lose points (measured in doc/robustness.md).
      if(inexact_bad EQUAL 0)
        message(FATAL_ERROR "no inexact run was classified as failed: the checks detect nothing")
      endif()
      foreach(f robustness_summary.csv robustness_failure.dat robustness_tets.dat robustness_plots.gp)
        if(NOT EXISTS ${RD_OUT}/${f})
          message(FATAL_ERROR "missing output ${f}")
        endif()
      endforeach()
      message(STATUS "${runs} runs: ${exact_runs} exact, all ok; ${inexact_bad} of ${inexact_runs} inexact failed")
    else()
      list(GET outcomes 0 first)
      list(GET outcomes 1 second)
      list(GET outcomes 2 third)
      if(NOT first STREQUAL "crashed" OR NOT second STREQUAL "timed_out" OR NOT third STREQUAL "ok")
        message(FATAL_ERROR "expected crashed, timed_out, ok; got ${outcomes}\n${out}")
      endif()
    endif()
  elseif(RD_CHECK STREQUAL "doxygen")
    # The repository's configuration, with the output moved into the build tree.
    file(REMOVE_RECURSE ${RD_OUT})
    file(MAKE_DIRECTORY ${RD_OUT})
    file(READ ${RD_SOURCE_DIR}/doc/Doxyfile config)
    file(WRITE ${RD_OUT}/Doxyfile "${config}\nOUTPUT_DIRECTORY = ${RD_OUT}\nWARN_LOGFILE = ${RD_OUT}/warnings.log\n")
    execute_process(COMMAND ${RD_DOXYGEN} ${RD_OUT}/Doxyfile WORKING_DIRECTORY ${RD_SOURCE_DIR}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    set(log "")
    if(EXISTS ${RD_OUT}/warnings.log)
      file(READ ${RD_OUT}/warnings.log log)
    endif()
    string(STRIP "${log}" log)
    if(NOT rc EQUAL 0 OR NOT log STREQUAL "")
      message(FATAL_ERROR "doxygen doc/Doxyfile: exit ${rc}, warnings:\n${log}\n${err}")
    endif()
    if(NOT EXISTS ${RD_OUT}/html/index.html)
      message(FATAL_ERROR "doxygen wrote no html/index.html")
    endif()
  else()
    message(FATAL_ERROR "RD_CHECK must be sweep, faults or doxygen")
  endif()
  return()
endif()

# --- included: add the tests --------------------------------------------------------
if(TARGET rd_robustness)
  foreach(check sweep faults)
    add_test(NAME rd_robustness_${check}
             COMMAND ${CMAKE_COMMAND} -DRD_CHECK=${check} -DRD_TOOL=$<TARGET_FILE:rd_robustness>
                     -DRD_OUT=${CMAKE_CURRENT_BINARY_DIR}/rd_robustness_${check}
                     -P ${CMAKE_CURRENT_LIST_FILE})
    set_tests_properties(rd_robustness_${check} PROPERTIES TIMEOUT 120)
  endforeach()
endif()

find_program(RD_DOXYGEN_EXECUTABLE doxygen)
if(RD_DOXYGEN_EXECUTABLE)
  add_test(NAME doxygen_no_warnings
           COMMAND ${CMAKE_COMMAND} -DRD_CHECK=doxygen -DRD_DOXYGEN=${RD_DOXYGEN_EXECUTABLE}
                   -DRD_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DRD_OUT=${CMAKE_CURRENT_BINARY_DIR}/doxygen
                   -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(doxygen_no_warnings PROPERTIES TIMEOUT 300)
else()
  message(STATUS "doxygen not found: test doxygen_no_warnings skipped")
endif()
