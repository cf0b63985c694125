# Short DEM runs on a study's powder that measure the continuum models' constants.
add_library(diefill_calibrate calibration.cpp)
add_library(diefill::calibrate ALIAS diefill_calibrate)
target_include_directories(diefill_calibrate PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(diefill_calibrate
  PUBLIC diefill::geometry diefill::io
  PRIVATE diefill::dem nlohmann_json::nlohmann_json fmt::fmt diefill_warnings)
