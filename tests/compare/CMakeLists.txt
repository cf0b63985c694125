add_executable(compare_tests cell_mapping_test.cpp grid_fields_test.cpp)
target_link_libraries(compare_tests PRIVATE diefill::compare diefill::geometry diefill::io GTest::gtest_main diefill_warnings)
gtest_discover_tests(compare_tests PROPERTIES LABELS "unit")
