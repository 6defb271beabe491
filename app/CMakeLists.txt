# app/: the command-line program. Only case_file.cc and sph_case.cc include deal.II (slow to
# compile); they form hyflume_caseio. Output, progress and the runner are plain C++.
# The version stamp, git describe at every build (app/version.cmake).
add_custom_target(hyflume_version_stamp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${HYFLUME_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/version.cc
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.cc
  COMMENT "version stamp")

add_library(hyflume_caseio STATIC case_file.cc sph_case.cc csv_table.cc fnpt_case.cc solvers.cc)
target_include_directories(hyflume_caseio PUBLIC ${HYFLUME_SOURCE_DIR})
target_link_libraries(hyflume_caseio PUBLIC hyflume_sph hyflume_fnpt nlohmann_json::nlohmann_json PRIVATE csv)
hyflume_use_dealii(hyflume_caseio)

add_library(hyflume_runtime STATIC run_output.cc snapshot_writer.cc checkpoint.cc progress.cc sph_runner.cc fnpt_runner.cc run_case.cc
            ${CMAKE_CURRENT_BINARY_DIR}/version.cc)
add_dependencies(hyflume_runtime hyflume_version_stamp)
target_include_directories(hyflume_runtime PUBLIC ${HYFLUME_SOURCE_DIR} PRIVATE ${HDF5_C_INCLUDE_DIRS} ${MPI_C_INCLUDE_DIRS})
target_link_libraries(hyflume_runtime PUBLIC hyflume_caseio hyflume_sph nlohmann_json::nlohmann_json
                      PRIVATE pugixml::pugixml ${HDF5_C_LIBRARIES} MPI::MPI_C)

add_executable(hyflume main.cc)
target_compile_definitions(hyflume PRIVATE HYFLUME_CASES_DIR="${HYFLUME_SOURCE_DIR}/cases")
target_link_libraries(hyflume PRIVATE hyflume_runtime hyflume_caseio CLI11::CLI11)
