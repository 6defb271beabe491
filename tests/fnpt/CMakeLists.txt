# Tests of fnpt/: unit tests of the plain pieces and physics checks of the wave tank at coarse
# resolution against analytic references (linear dispersion relation, linear standing waves,
# conservation). Each test runs in a few seconds in Release on one core.
add_executable(fnpt_tests
  test_surface_operators.cc
  test_dispersion.cc
  test_standing_wave.cc
  test_sampler.cc
  test_wavemaker.cc
  test_relaxation.cc
  test_checkpoint.cc
  test_laplace_assembly.cc)
target_link_libraries(fnpt_tests PRIVATE hyflume_fnpt GTest::gtest_main)
# Two deal.II threads (the suite's command sets DEAL_II_NUM_THREADS=1 for the rest): the threaded
# assembly and the bit-for-bit checkpoint tests then run threaded; the tests that need one thread
# set it themselves (MultithreadInfo::set_thread_limit).
gtest_discover_tests(fnpt_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS "fnpt" ENVIRONMENT "DEAL_II_NUM_THREADS=2")

# The breaking stop of cases/fnpt_breaking.prm at coarse resolution (a third of the cells, twice the
# step): exit code 3 with the location on the slope and the time in run.json and the log.
add_test(NAME fnpt.breaking_stops_on_the_slope
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_breaking.sh $<TARGET_FILE:hyflume>
                 ${CMAKE_CURRENT_SOURCE_DIR}/../../cases/fnpt_breaking.prm
                 --set "FNPT/Mesh/Cells along x=100" --set "FNPT/Time stepping/Time step=0.01"
                 --set "FNPT/Time stepping/Filter interval=10")
set_tests_properties(fnpt.breaking_stops_on_the_slope PROPERTIES LABELS "fnpt" TIMEOUT 60)

# MPI (issue 4): two ranks with the PETSc solvers (MUMPS, BoomerAMG) reproduce the serial UMFPACK
# gauges to 1e-8 on the regular-wave flume at coarse size.
add_test(NAME fnpt.mpi_two_ranks_reproduce_serial_gauges
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_matches_serial.sh $<TARGET_FILE:hyflume>
                 ${CMAKE_CURRENT_SOURCE_DIR}/../../cases/fnpt_flume_regular.prm)
set_tests_properties(fnpt.mpi_two_ranks_reproduce_serial_gauges PROPERTIES LABELS "fnpt" TIMEOUT 120 PROCESSORS 2)
