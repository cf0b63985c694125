# The study handed to other DEM engines (LAMMPS, LIGGGHTS) and their results read back.
add_library(diefill_engines
  manifest.cpp
  engine_study.cpp
  lammps_blocks.cpp
  data_file.cpp
  lammps_deck.cpp
  liggghts_deck.cpp
  export.cpp
  dump_commands.cpp
)
add_library(diefill::engines ALIAS diefill_engines)
target_include_directories(diefill_engines PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(diefill_engines
  PUBLIC diefill::geometry diefill::dem diefill::io
  PRIVATE nlohmann_json::nlohmann_json fmt::fmt diefill_warnings)
