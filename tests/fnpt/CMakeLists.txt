# Tests of fnpt/: unit tests of the plain pieces and physics checks of the wave tank at coarse
# resolution against analytic references (linear dispersion relation, linear standing waves,
# conservation). Each test runs in a few seconds in Release on one core.
add_executable(fnpt_tests
  test_surface_operators.cc
  test_dispersion.cc
  test_standing_wave.cc
  test_sampler.cc
  test_wavemaker.cc)
target_link_libraries(fnpt_tests PRIVATE hyflume_fnpt GTest::gtest_main)
gtest_discover_tests(fnpt_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS "fnpt")
