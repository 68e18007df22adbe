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

# #16's bar for the push: the revised femur and elephant at g = 20 (rd_mesh's
# defaults) leave no tet inverted by the 1,000 pushes; femur's does with
# the sliver step's push check off (so the check can fail, and the step is
# what brings those pushes back).
add_test(NAME cli.rd_simulate.revised_pushes_come_back
  COMMAND /usr/bin/python3 -c "import json,subprocess,sys
mesh,sim,data,out=sys.argv[1:5]
def pushes(name,*a):
    m=out+'/'+name+'.mesh'; p=subprocess.run([mesh,data+'/'+name.split('_')[0]+'.off','--algorithm','revised','--granularity','20','--report','none','--quiet','--output',m,*a],capture_output=True,text=True); assert p.returncode==0, p.stderr
    p=subprocess.run([sim,m,'--no-condition','--report','json','--quiet'],capture_output=True,text=True); assert p.returncode==0, p.stderr
    f=json.loads(p.stdout); assert f['pushes']==1000, f['pushes']; return f['inverted_tets']
assert pushes('femur')==[], 'femur'
assert pushes('elephant')==[], 'elephant'
off=pushes('femur_off','--push-check','off'); assert len(off)>0, off
print('pushes come back; with the check off femur inverts', len(off))"
          $<TARGET_FILE:rd_mesh> $<TARGET_FILE:rd_simulate> ${RD_DATA_DIR}/meshes ${rd_simulate_out})
set_tests_properties(cli.rd_simulate.revised_pushes_come_back PROPERTIES TIMEOUT 600
  PASS_REGULAR_EXPRESSION "pushes come back")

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
  # The preconditioners change the iterations, not the motion: on the sphere
  # in cm (stiff, as the liver in mm is), the two-level one (the default)
  # and the diagonal give the lift of a solve to 1e-8 within 1e-3, the
  # two-level one in fewer iterations; the guess is extrapolated only
  # without a cap on the iterations.
  add_test(NAME cli.rd_corotational_fem.preconditioners_agree
    COMMAND /usr/bin/python3 -c "import subprocess,sys,re
def run(*a):
    p=subprocess.run([sys.argv[1],sys.argv[2],'--frames','30','--unit','cm','--quiet',*a],capture_output=True,text=True); assert p.returncode==0, p.stderr; return p.stdout
def fig(out,name): return re.search(r'\\| '+re.escape(name)+r' \\| ([^|]+) \\|',out).group(1).strip()
two=run(); jac=run('--preconditioner','jacobi'); capped=run('--cg-iterations','5'); ref=run('--preconditioner','jacobi','--cg-tolerance','1e-8')
lt=float(fig(two,'largest lift of the pulled vertices (m)')); lj=float(fig(jac,'largest lift of the pulled vertices (m)'))
it=float(fig(two,'CG iterations per frame (mean / max)').split('/')[0]); ij=float(fig(jac,'CG iterations per frame (mean / max)').split('/')[0])
lr=float(fig(ref,'largest lift of the pulled vertices (m)'))
assert lr>0 and abs(lt-lr)<=1e-3*lr and abs(lj-lr)<=1e-3*lr, (lt,lj,lr)
assert it<ij, (it,ij)
assert fig(two,'preconditioner / builds').startswith('two-level') and fig(two,'CG\\'s guess')=='2 v - v_prev' and fig(capped,'CG\\'s guess')=='v', (two,capped)
print(lt,lj,it,ij)"
            $<TARGET_FILE:rd_corotational_fem> ${rd_simulate_out}/revised.mesh)
  set_tests_properties(cli.rd_corotational_fem.preconditioners_agree PROPERTIES DEPENDS cli.rd_simulate.revised_sphere_and_meshio)
endif()
