add_executable(geometry_tests
  outline_test.cpp
  grid_test.cpp
  study_file_test.cpp
  study_section_test.cpp
  model_table_test.cpp
  wall_sets_test.cpp
  drawing_outline_test.cpp
  initial_state_test.cpp
)
target_link_libraries(geometry_tests PRIVATE diefill::geometry diefill::io tomlplusplus::tomlplusplus fmt::fmt GTest::gtest_main diefill_warnings)
target_compile_definitions(geometry_tests PRIVATE DIEFILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(geometry_tests PROPERTIES LABELS "unit")
