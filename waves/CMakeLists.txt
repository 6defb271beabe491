# waves/: wave theory shared by both solvers (standard library only).
add_library(hyflume_waves STATIC
  dispersion.cc
  wavemaker.cc
  second_order_wavemaker.cc
  analytic_waves.cc
  time_series.cc)
target_include_directories(hyflume_waves PUBLIC ${HYFLUME_SOURCE_DIR})
target_link_libraries(hyflume_waves PRIVATE hyflume_fast_flags)
