add_executable(pipeline_tests stages_test.cpp sweep_test.cpp)
target_link_libraries(pipeline_tests PRIVATE diefill::pipeline GTest::gtest_main diefill_warnings)
target_compile_definitions(pipeline_tests PRIVATE DIEFILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(pipeline_tests PROPERTIES LABELS "unit")
