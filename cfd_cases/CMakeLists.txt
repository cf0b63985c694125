# OpenFOAM cases from a Study: blockMesh from the outline's rectangles, the
# models' templates (cfd_cases/templates/), running and watching a case.
add_library(diefill_cfd_cases
  block_mesh.cpp
  snappy_mesh.cpp
  mesh_check.cpp
  templates.cpp
  models.cpp
  models/interfoam.cpp
  models/kinetic.cpp
  models/mixing.cpp
  kinetic_closures.cpp
  start_fill.cpp
  start_refit.cpp
  case_writer.cpp
  runner.cpp
  powder_motion.cpp
  field_file.cpp
  resources.cpp
)
add_library(diefill::cfd_cases ALIAS diefill_cfd_cases)
target_include_directories(diefill_cfd_cases PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(diefill_cfd_cases
  PUBLIC diefill::geometry diefill::io fmt::fmt
  PRIVATE nlohmann_json::nlohmann_json diefill_warnings)
# Templates are read at run time from the source tree (or DIEFILL_CFD_TEMPLATES,
# or share/diefill/cfd_templates next to an installed binary): editing a
# template needs no rebuild.
target_compile_definitions(diefill_cfd_cases PRIVATE DIEFILL_CFD_TEMPLATES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/templates")
install(DIRECTORY templates/ DESTINATION share/diefill/cfd_templates USE_SOURCE_PERMISSIONS)
