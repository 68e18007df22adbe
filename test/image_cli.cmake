# Image segmentation: NIfTI for the library test and rd_segment, CLI tests.
if(TARGET RevisedDelaunay::NIfTI)
  if(TARGET test_image_segmentation)
    target_link_libraries(test_image_segmentation PRIVATE RevisedDelaunay::NIfTI)
  endif()
  if(TARGET rd_segment)
    target_link_libraries(rd_segment PRIVATE RevisedDelaunay::NIfTI)
  endif()
endif()

# rd_mesh on images (options --label, --segmentation, --seed-point added by the
# lead to rd_mesh.cpp): bad labels and seeds fail with a clear message and no
# output; rd_segment refuses the same way.
if(TARGET rd_mesh AND EXISTS ${RD_DATA_DIR}/images/liver.inr.gz)
  set(rd_image_out ${CMAKE_CURRENT_BINARY_DIR}/image_cli_out)
  file(MAKE_DIRECTORY ${rd_image_out})
  set(liver ${RD_DATA_DIR}/images/liver.inr.gz)
  add_test(NAME cli.rd_mesh.image_empty_label
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:rd_mesh>|${liver}|--label|7|--output|${rd_image_out}/empty.mesh"
            "-DMESSAGE=label 7 is empty.*values present: 0, 84, 85, 127, 255" -DOUTPUT=${rd_image_out}/empty.mesh
            -DEXIT=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
  add_test(NAME cli.rd_mesh.image_seed_outside
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:rd_mesh>|${liver}|--label|255|--seed-point|1,1,1|--output|${rd_image_out}/seed.mesh"
            "-DMESSAGE=seed point.*outside the organ" -DOUTPUT=${rd_image_out}/seed.mesh
            -DEXIT=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
  add_test(NAME cli.rd_mesh.image_missing
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:rd_mesh>|${rd_image_out}/nothing.inr.gz|--label|1|--output|${rd_image_out}/missing.mesh"
            "-DMESSAGE=nothing.inr.gz.*does not exist" -DOUTPUT=${rd_image_out}/missing.mesh
            -DEXIT=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
endif()
if(TARGET rd_segment AND EXISTS ${RD_DATA_DIR}/images/liver.inr.gz)
  add_test(NAME cli.rd_segment.empty_label
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:rd_segment>|${RD_DATA_DIR}/images/liver.inr.gz|--label|7|--quiet"
            "-DMESSAGE=label 7 is empty" -DEXIT=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_failure.cmake)
endif()

# Images of any topology (issue 17): the skull by the iso-surface, the
# balloon's refusal naming the way out, Space-Disassembling straight from
# the image, a hollow ball through all three meshers, --list-labels.
if(TARGET rd_mesh AND TARGET rd_segment AND EXISTS ${RD_DATA_DIR}/images/skull_2.9.inr)
  add_test(NAME cli.images.any_topology
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/image_cli_check.py $<TARGET_FILE:rd_mesh>
            $<TARGET_FILE:rd_segment> ${RD_DATA_DIR}/images/skull_2.9.inr ${RD_DATA_DIR}/images/liver.inr.gz
            ${CMAKE_CURRENT_SOURCE_DIR}/data/hollow_sphere.off ${CMAKE_CURRENT_BINARY_DIR}/image_cli_out)
  set_tests_properties(cli.images.any_topology PROPERTIES PASS_REGULAR_EXPRESSION "image CLI checks passed"
                                                           TIMEOUT 600)
endif()
