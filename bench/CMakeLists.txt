# bench/: micro-benchmarks of the SPH hot loops (not tests; docs/performance.md says how each is run).
add_executable(sweep_ab sweep_ab.cc)
target_link_libraries(sweep_ab PRIVATE hyflume_sph hyflume_fast_flags CLI11::CLI11)
add_executable(record_transpose record_transpose.cc)
target_link_libraries(record_transpose PRIVATE hyflume_sph hyflume_fast_flags)
add_executable(single_precision_sweeps single_precision_sweeps.cc)
target_link_libraries(single_precision_sweeps PRIVATE hyflume_sph hyflume_fast_flags CLI11::CLI11)
