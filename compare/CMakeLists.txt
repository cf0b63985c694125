# The comparison: both results on one grid, metrics and writers.
add_library(diefill_compare
  dem_frame.cpp
  dem_source.cpp
  dump_table.cpp
  engine_dump.cpp
  openfoam_case.cpp
  cell_mapping.cpp
  cfd_mass.cpp
  grid_fields.cpp
  metrics.cpp
  writers.cpp
  run.cpp
  series.cpp
  rest.cpp
  replicates.cpp
  sensitivity.cpp
)
add_library(diefill::compare ALIAS diefill_compare)
target_include_directories(diefill_compare PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(diefill_compare
  PUBLIC diefill::geometry diefill::dem diefill::io diefill::cfd_cases diefill::engines
  PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOGeometry VTK::IOParallel VTK::ParallelCore VTK::IOXML
          nlohmann_json::nlohmann_json fmt::fmt diefill_warnings)
