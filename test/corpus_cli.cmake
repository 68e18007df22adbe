# The corpus check in ctest (issue 13): CGAL's small and mid-size sample
# meshes through rd_corpus: the original, two rotations and two scalings, at
# g = 5, 10, 20, 40, the revised mesher keeping every facet and vertex and
# both meshers giving an embedded valid mesh. scripts/corpus runs every
# input (doc/corpus.md); the inputs it finds failing are listed there, not
# here, until the recovery handles them.
if(TARGET rd_corpus AND EXISTS ${RD_DATA_DIR}/meshes/femur.off)
  set(rd_corpus_groups
    "tiny:reference_tetrahedron.off,tet-shuffled.off,tetrahedron.off,pyramid.off,beam.off,cube_quad.off,cube_poly.off,prim.off,corner_poly.off,hedra.off,octahedron.off,cheese-box.off,cube.off,fandisk-box.off,horizons-domain.off,small_cube.off,translated-cube.off,corner.off,corner_with_sharp_edge.off,icosahedron.off,quint_tris.off,cube-shuffled.off,cube4-shuffled.off,colored_tetra.ply"
    "small:3torus.off,star.off,P.off,torus_quad.off,hole.off,cross_quad.off,tripod.off,mpi.off,cross.off,u.off,double-torus-example.off"
    "round:blob-closed.off,ellipsoid.off,geosphere.off,itemb.off,sphere.off,sphere.ply,sphere.stl,eight.off"
    "cad:dragknob.off,pipe.off,part.off,mpi_triang.off"
    "mid:helmet.off,rotor.off,cactus.off,spool.off")
  foreach(group ${rd_corpus_groups})
    string(REPLACE ":" ";" parts "${group}")
    list(GET parts 0 name)
    list(GET parts 1 files)
    string(REPLACE "," ";" files "${files}")
    set(paths "")
    foreach(f ${files})
      list(APPEND paths ${RD_DATA_DIR}/meshes/${f})
    endforeach()
    add_test(NAME corpus.${name} COMMAND $<TARGET_FILE:rd_corpus> --quiet ${paths})
    set_tests_properties(corpus.${name} PROPERTIES PASS_REGULAR_EXPRESSION "summary: [0-9]+ runs, 0 broke a promise"
                                                   TIMEOUT 900)
  endforeach()
  # Two CAD copies whose flat faces, scaled by 1e-3, have pairs of nearly
  # coplanar facets with the other diagonal in the mesh (session 14's flat
  # quad fill, recover_edges.h): every facet kept, at g = 20.
  add_test(NAME corpus.cad_flat_quads
    COMMAND $<TARGET_FILE:rd_corpus> --quiet --granularity 20 --variants scale1e-3 --algorithms revised
            ${RD_DATA_DIR}/meshes/boeing.off ${RD_DATA_DIR}/meshes/oblong.off)
  set_tests_properties(corpus.cad_flat_quads PROPERTIES PASS_REGULAR_EXPRESSION "summary: 2 runs, 0 broke a promise"
                                                        TIMEOUT 900)
  # CAD parts whose exactly planar faces carry long fans of facets that
  # the Delaunay tetrahedralization crosses inside the plane (session 16's
  # flip in the plane, recover_edges.h): turbine and oblong-shuffled failed
  # as given, anchor's scaled copies too; every facet kept, at g = 20.
  add_test(NAME corpus.cad_planar_fans
    COMMAND $<TARGET_FILE:rd_corpus> --quiet --granularity 20 --variants original,scale1e-3 --algorithms revised
            ${RD_DATA_DIR}/meshes/turbine.off ${RD_DATA_DIR}/meshes/oblong-shuffled.off ${RD_DATA_DIR}/meshes/anchor.off)
  set_tests_properties(corpus.cad_planar_fans PROPERTIES PASS_REGULAR_EXPRESSION "summary: 6 runs, 0 broke a promise"
                                                         TIMEOUT 900)
  # A CAD copy whose recovery needs TetGen's point in a Schoenhardt
  # polyhedron (session 17, recover_edges.h): joint scaled by 1e-3 failed
  # before; every facet kept, at g = 20.
  add_test(NAME corpus.cad_schoenhardt
    COMMAND $<TARGET_FILE:rd_corpus> --quiet --granularity 20 --variants scale1e-3 --algorithms revised
            ${RD_DATA_DIR}/meshes/joint.off)
  set_tests_properties(corpus.cad_schoenhardt PROPERTIES PASS_REGULAR_EXPRESSION "summary: 1 runs, 0 broke a promise"
                                                         TIMEOUT 900)
  # CAD copies whose recovery needs a reflex edge of a blocking face removed
  # after its ring is shrunk, undone when it does not help (session 18,
  # recover_edges.h): each of these failed before; every facet kept, at g = 20.
  add_test(NAME corpus.cad_flipnm
    COMMAND $<TARGET_FILE:rd_corpus> --quiet --granularity 20 --variants rotate1 --algorithms revised
            ${RD_DATA_DIR}/meshes/oblong.off ${RD_DATA_DIR}/meshes/rotor_small.off ${RD_DATA_DIR}/meshes/turbine.off)
  set_tests_properties(corpus.cad_flipnm PROPERTIES PASS_REGULAR_EXPRESSION "summary: 3 runs, 0 broke a promise"
                                                    TIMEOUT 900)
  # A CAD copy that neither of the first two passes recovers, and the third
  # does: points put on the surface where its rounds fail, every one taken
  # off again (session 20, recover_boundary.h); every facet kept, at g = 20.
  add_test(NAME corpus.cad_surface_points
    COMMAND $<TARGET_FILE:rd_corpus> --quiet --granularity 20 --variants scale1e3 --algorithms revised
            ${RD_DATA_DIR}/meshes/cheese.off)
  set_tests_properties(corpus.cad_surface_points PROPERTIES PASS_REGULAR_EXPRESSION "summary: 1 runs, 0 broke a promise"
                                                           TIMEOUT 900)
endif()
