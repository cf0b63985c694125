# DEM output: HDF5 frames, ParaView files and checkpoints.
add_library(diefill_dem_io
  frame.cpp
  checkpoint.cpp
  run.cpp
  history.cpp
  progress.cpp
  resources.cpp
  wall_output.cpp
  outflow.cpp
  vtk_files.cpp
  wall_vtk.cpp
)
add_library(diefill::dem_io ALIAS diefill_dem_io)
target_link_libraries(diefill_dem_io
  PUBLIC diefill::dem diefill::io
  PRIVATE nlohmann_json::nlohmann_json VTK::CommonCore VTK::CommonDataModel VTK::IOXML fmt::fmt diefill_warnings)
