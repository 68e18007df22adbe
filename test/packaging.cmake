# Packaging: find_package from an installed tree, every public header
# compiles on its own, and the internal headers compile.
add_test(NAME packaging.find_package_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/consumer.cmake)

file(GLOB_RECURSE rd_public_headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/RevisedDelaunay/*.h)
get_target_property(rd_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
# Public headers one by one; the internal ones (included by them) in one
# translation unit, which keeps the check of their own includes at a tenth
# of the cost (31 headers, about 140 s of compiler time when alone).
set(rd_internal_tu ${CMAKE_CURRENT_BINARY_DIR}/all_internal_headers.cpp)
set(rd_internal_includes "")
foreach(h ${rd_public_headers})
  if(h MATCHES "/internal/")
    string(APPEND rd_internal_includes "#include <${h}>\n")
  endif()
endforeach()
file(WRITE ${rd_internal_tu}.in "${rd_internal_includes}")
configure_file(${rd_internal_tu}.in ${rd_internal_tu} COPYONLY)
add_test(NAME packaging.internal_headers_together
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -Wall -Wextra -Werror -DCGAL_EIGEN3_ENABLED
          -I${PROJECT_SOURCE_DIR}/include -I${rd_eigen_inc} ${rd_internal_tu})
foreach(h ${rd_public_headers})
  if(h MATCHES "/internal/")
    continue()
  endif()
  set(rd_extra_inc "")
  if(h MATCHES "read_nifti.h$")
    # The optional NIfTI reader needs niftiio's headers (RevisedDelaunay::NIfTI).
    if(NOT TARGET RevisedDelaunay::NIfTI)
      continue()
    endif()
    set(rd_extra_inc -I${RD_NIFTI_INCLUDE_DIR})
  endif()
  add_test(NAME packaging.header_alone.${h}
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -Wall -Wextra -Werror -DCGAL_EIGEN3_ENABLED
            -I${PROJECT_SOURCE_DIR}/include -I${rd_eigen_inc} ${rd_extra_inc} -x c++ ${PROJECT_SOURCE_DIR}/include/${h})
endforeach()
