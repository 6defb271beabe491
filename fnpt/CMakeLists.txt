# fnpt/: deal.II FNPT numerical wave tank (see issue 4 and ../shared/design/fnpt-design-notes.md).
# deal.II translation units are slow to compile (~40 s each on two cores): the deal.II code is kept
# in four of them (flume_mesh, laplace_solver, wave_tank, field_output); everything else, and every
# header the program and the tests include (config.h, wave_tank.h, sampler.h, breaking_monitor.h,
# field_output.h, wavemaker.h, surface_operators.h), is plain C++.
add_library(hyflume_fnpt STATIC
  config.cc
  surface_operators.cc
  wavemaker.cc
  paddle_motion.cc
  breaking_monitor.cc
  sampler.cc
  flume_mesh.cc
  laplace_solver.cc
  wave_tank.cc
  field_output.cc)
target_include_directories(hyflume_fnpt PUBLIC ${HYFLUME_SOURCE_DIR})
hyflume_use_dealii(hyflume_fnpt)
# The field snapshots are handed to the app, which writes them (app/snapshot_writer.h): no HDF5 here.
target_link_libraries(hyflume_fnpt PUBLIC hyflume_waves)
# CHOLMOD (SuiteSparse, libsuitesparse-dev): the default direct solver of the Laplace problems.
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
target_link_libraries(hyflume_fnpt PRIVATE ${CHOLMOD_LIBRARY})
