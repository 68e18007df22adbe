# Command-line tests of rd_delaunay (the Delaunay insertion core) on the small
# inputs of test/data: exact results, inexact runs that must end, errors.
if(TARGET rd_delaunay)
  set(rd_dd ${CMAKE_CURRENT_SOURCE_DIR}/data)

  # exact predicates, no jitter: every point in, Delaunay on every face checked
  add_test(NAME rd_delaunay_grid5_exact
           COMMAND $<TARGET_FILE:rd_delaunay> ${rd_dd}/grid_5.xyz --report json --quiet)
  set_tests_properties(rd_delaunay_grid5_exact PROPERTIES PASS_REGULAR_EXPRESSION
    "\"inserted\": 125,.*\"failed\": 0,.*\"inverted_tets\": 0,.*\"non_delaunay_faces\": 0,")

  add_test(NAME rd_delaunay_cospherical_exact
           COMMAND $<TARGET_FILE:rd_delaunay> ${rd_dd}/delaunay_cospherical.xyz --report json --quiet)
  set_tests_properties(rd_delaunay_cospherical_exact PROPERTIES PASS_REGULAR_EXPRESSION
    "\"inserted\": 512,.*\"inverted_tets\": 0,.*\"flat_tets\": 0,.*\"non_delaunay_faces\": 0,")

  add_test(NAME rd_delaunay_coplanar_exact_grid
           COMMAND $<TARGET_FILE:rd_delaunay> ${rd_dd}/delaunay_coplanar.xyz --location grid --report json --quiet)
  set_tests_properties(rd_delaunay_coplanar_exact_grid PROPERTIES PASS_REGULAR_EXPRESSION
    "\"failed\": 0,.*\"inverted_tets\": 0,.*\"flat_tets\": 0,.*\"non_delaunay_faces\": 0,")

  add_test(NAME rd_delaunay_duplicates_exact
           COMMAND $<TARGET_FILE:rd_delaunay> ${rd_dd}/delaunay_duplicates.xyz --report json --quiet)
  set_tests_properties(rd_delaunay_duplicates_exact PROPERTIES PASS_REGULAR_EXPRESSION
    "\"inserted\": 64,\n  \"duplicates\": 64,")

  add_test(NAME rd_delaunay_grid5_jitter_output
           COMMAND $<TARGET_FILE:rd_delaunay> ${rd_dd}/grid_5.xyz --jitter 1e-4 --seed 7
                   --output ${CMAKE_CURRENT_BINARY_DIR}/rd_delaunay_grid5.mesh --quiet)
  set_tests_properties(rd_delaunay_grid5_jitter_output PROPERTIES PASS_REGULAR_EXPRESSION
    "inserted 125\n")

  # inexact predicates on degenerate inputs, with and without the check and
  # the jitter: the command must end and say what failed
  foreach(input grid_5 delaunay_cospherical delaunay_coplanar delaunay_duplicates)
    foreach(vis on off)
      foreach(jit 0 1e-4)
        add_test(NAME rd_delaunay_${input}_inexact_vis_${vis}_jitter_${jit}
                 COMMAND $<TARGET_FILE:rd_delaunay> ${rd_dd}/${input}.xyz --predicates inexact
                         --visibility ${vis} --jitter ${jit} --location grid --quiet)
        set_tests_properties(rd_delaunay_${input}_inexact_vis_${vis}_jitter_${jit} PROPERTIES
          PASS_REGULAR_EXPRESSION "failed [0-9]+\n.*flat_or_inverted_created [0-9]+\n.*overlap ")
      endforeach()
    endforeach()
  endforeach()

  # errors: exit 1 and a message naming the problem (a crash fails these)
  function(rd_delaunay_expect_failure name message)
    string(REPLACE ";" "|" args "${ARGN}")
    add_test(NAME ${name}
      COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:rd_delaunay>|${args}" -DMESSAGE=${message} -DEXIT=1
              -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
  endfunction()
  rd_delaunay_expect_failure(rd_delaunay_malformed "delaunay_malformed.xyz:3: expected three numbers"
                             ${rd_dd}/delaunay_malformed.xyz)
  rd_delaunay_expect_failure(rd_delaunay_missing "cannot open .*no_such_file.xyz" ${rd_dd}/no_such_file.xyz)
  rd_delaunay_expect_failure(rd_delaunay_bad_option "--predicates must be exact or inexact, not 'fuzzy'"
                             ${rd_dd}/grid_5.xyz --predicates fuzzy)
  rd_delaunay_expect_failure(rd_delaunay_bad_output "unknown output format '.unknown'"
                             ${rd_dd}/grid_5.xyz --output out.unknown)
endif()
