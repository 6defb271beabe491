# sph/: the particle solver. Standard library, OpenMP and (later) Eigen only: no deal.II here.
add_library(hyflume_sph STATIC
  particles.cc
  neighbour_search.cc
  delta_sph.cc
  geometry.cc
  simulation.cc
  motion.cc)
target_include_directories(hyflume_sph PUBLIC ${HYFLUME_SOURCE_DIR})
target_link_libraries(hyflume_sph PUBLIC OpenMP::OpenMP_CXX hyflume_waves PRIVATE hyflume_fast_flags)
