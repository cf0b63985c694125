# The diefill command: thin subcommands over the libraries.
add_executable(diefill
  main.cpp
  check_command.cpp
  calibrate_command.cpp
  dem_command.cpp
  cfd_command.cpp
  compare_command.cpp
  study_command.cpp
  sweep_command.cpp
)
target_link_libraries(diefill PRIVATE diefill::geometry diefill::io diefill::dem_io diefill::cfd_cases diefill::compare diefill::calibrate diefill::pipeline CLI11::CLI11 fmt::fmt diefill_warnings)
# The study command runs the plot scripts and the report generator from the source tree.
target_compile_definitions(diefill PRIVATE DIEFILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(diefill PRIVATE nlohmann_json::nlohmann_json)
