# What runs around the solvers: a study's stages (marks, jobs side by side,
# failures and interruptions) and the whole study run on them; a sweep's plan,
# its child processes, its table and its Slurm script; the shell words they write.
add_library(diefill_pipeline
  stages.cpp
  shell.cpp
  json_file.cpp
  process_pool.cpp
  sweep_plan.cpp
  sweep_run.cpp
  sweep_collect.cpp
  slurm.cpp
  study_run.cpp
)
add_library(diefill::pipeline ALIAS diefill_pipeline)
target_include_directories(diefill_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(diefill_pipeline
  PUBLIC diefill::io diefill::geometry nlohmann_json::nlohmann_json
  PRIVATE diefill::dem_io diefill::cfd_cases diefill::compare diefill::calibrate
  PRIVATE fmt::fmt diefill_warnings)
