# hyflume: coupled FNPT-SPH numerical wave flume.
# One library per module (waves, sph, fnpt, coupling) plus the command-line program (app).
# sph/ and waves/ never see deal.II headers, so they build and test fast; fnpt/, coupling/ and the
# case-file layer in app/ are the only places that include deal.II.
cmake_minimum_required(VERSION 3.25)
project(hyflume VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HYFLUME_NATIVE "Optimise the numerical kernels for the build machine (-march=native)" ON)
option(HYFLUME_BUILD_TESTS "Build the ctest suite" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(deal.II 9.4.0 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR} /usr/share/cmake/deal.II)
if(NOT DEAL_II_TARGET_CONFIG_INCLUDED)
  include(${DEAL_II_TARGET_CONFIG}) # imported targets deal.ii / deal.ii.g with their dependencies
  set(DEAL_II_TARGET_CONFIG_INCLUDED TRUE)
endif()
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(pugixml REQUIRED)
# deal.II is built against the OpenMPI flavour of HDF5; the snapshot writer must use the same one,
# or two HDF5 libraries end up in one process.
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(MPI REQUIRED COMPONENTS C)

# Flags for the hot numerical code (sph/, waves/).
set(HYFLUME_FAST_FLAGS
  $<$<CONFIG:Release>:-O3 -fno-math-errno -fno-trapping-math>
  $<$<BOOL:${HYFLUME_NATIVE}>:-march=native>
  -Wall -Wextra)
add_library(hyflume_fast_flags INTERFACE)
target_compile_options(hyflume_fast_flags INTERFACE ${HYFLUME_FAST_FLAGS})

# Targets that include deal.II headers call this: include paths, definitions and the optimised
# deal.II library (what deal_ii_setup_target() does, in the keyword form of target_link_libraries).
# Headers of fnpt/ include deal.II, so its users inherit the paths (PUBLIC).
function(hyflume_use_dealii target)
  target_include_directories(${target} SYSTEM PUBLIC ${DEAL_II_INCLUDE_DIRS})
  target_compile_definitions(${target} PUBLIC ${DEAL_II_USER_DEFINITIONS})
  target_link_libraries(${target} PUBLIC ${DEAL_II_TARGET_RELEASE})
  target_link_options(${target} PUBLIC -rdynamic)
endfunction()

include_directories(${CMAKE_SOURCE_DIR})
set(HYFLUME_SOURCE_DIR ${CMAKE_SOURCE_DIR})

add_subdirectory(waves)
add_subdirectory(sph)
add_subdirectory(fnpt)
add_subdirectory(app)
add_subdirectory(bench)
if(HYFLUME_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
