# sph/: the particle solver. Standard library, OpenMP and (later) Eigen only: no deal.II here.
set(HYFLUME_SPH_SOURCES
  particles.cc
  neighbour_search.cc
  delta_sph.cc
  geometry.cc
  simulation.cc
  motion.cc)
add_library(hyflume_sph STATIC ${HYFLUME_SPH_SOURCES})
target_include_directories(hyflume_sph PUBLIC ${HYFLUME_SOURCE_DIR})
target_link_libraries(hyflume_sph PUBLIC OpenMP::OpenMP_CXX hyflume_waves PRIVATE hyflume_fast_flags)

# The same library without AVX-512, for the tests of the code paths that a build with
# HYFLUME_NATIVE=OFF or another CPU runs (the candidate filter select_within, the neighbour-record
# copy of the fluid sweeps). Built only for the tests.
add_library(hyflume_sph_portable STATIC EXCLUDE_FROM_ALL ${HYFLUME_SPH_SOURCES})
target_include_directories(hyflume_sph_portable PUBLIC ${HYFLUME_SOURCE_DIR})
target_compile_options(hyflume_sph_portable PRIVATE ${HYFLUME_FAST_FLAGS} -mno-avx512f)
target_link_libraries(hyflume_sph_portable PUBLIC OpenMP::OpenMP_CXX hyflume_waves)
