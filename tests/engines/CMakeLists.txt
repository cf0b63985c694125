add_executable(engines_tests lammps_blocks_test.cpp decks_test.cpp)
target_link_libraries(engines_tests PRIVATE diefill::engines diefill::dem diefill::geometry GTest::gtest_main diefill_warnings)
target_compile_definitions(engines_tests PRIVATE DIEFILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(engines_tests TEST_PREFIX "engines." PROPERTIES LABELS "unit")
