add_executable(pipeline_tests stages_test.cpp)
target_link_libraries(pipeline_tests PRIVATE diefill::pipeline GTest::gtest_main diefill_warnings)
gtest_discover_tests(pipeline_tests PROPERTIES LABELS "unit")
