# The diefill command: thin subcommands over the libraries.
add_executable(diefill
  main.cpp
  check_command.cpp
  calibrate_command.cpp
  dem_command.cpp
  cfd_command.cpp
  compare_command.cpp
  study_command.cpp
  data_dir.cpp
  sweep_command.cpp
  export_command.cpp
)
target_link_libraries(diefill PRIVATE diefill::geometry diefill::io diefill::dem_io diefill::cfd_cases diefill::compare diefill::calibrate diefill::pipeline diefill::engines CLI11::CLI11 fmt::fmt diefill_warnings)
# The plot scripts and the report generator: PREFIX/share/diefill once installed,
# else this source tree (cli/data_dir.cpp).
target_compile_definitions(diefill PRIVATE DIEFILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DIEFILL_VERSION="${PROJECT_VERSION}")
target_link_libraries(diefill PRIVATE nlohmann_json::nlohmann_json)
