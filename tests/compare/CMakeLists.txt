add_executable(compare_tests cell_mapping_test.cpp grid_fields_test.cpp)
target_link_libraries(compare_tests PRIVATE diefill::compare diefill::geometry diefill::io GTest::gtest_main diefill_warnings)
gtest_discover_tests(compare_tests PROPERTIES LABELS "unit")

# The VTK reader on real OpenFOAM cases (serial and decomposed).
add_executable(compare_openfoam_tests openfoam_reader_test.cpp)
target_link_libraries(compare_openfoam_tests PRIVATE diefill::compare GTest::gtest diefill_warnings)
add_test(NAME compare.openfoam_reader
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/openfoam_reader_test.sh $<TARGET_FILE:diefill>
                 $<TARGET_FILE:compare_openfoam_tests> ${PROJECT_SOURCE_DIR}/studies/ci-small.toml)
set_tests_properties(compare.openfoam_reader PROPERTIES LABELS "openfoam" TIMEOUT 300 SKIP_RETURN_CODE 77)
