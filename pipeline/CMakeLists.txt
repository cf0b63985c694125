# Running a study's stages: marks, jobs side by side, failures and interruptions.
add_library(diefill_pipeline stages.cpp)
add_library(diefill::pipeline ALIAS diefill_pipeline)
target_include_directories(diefill_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(diefill_pipeline
  PUBLIC diefill::io nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt diefill_warnings)
