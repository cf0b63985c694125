add_executable(dem_io_tests run_study_test.cpp run_study_3d_test.cpp)
target_link_libraries(dem_io_tests PRIVATE diefill::dem_io diefill::geometry VTK::IOXML VTK::CommonDataModel GTest::gtest_main diefill_warnings)
target_compile_definitions(dem_io_tests PRIVATE DIEFILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(dem_io_tests PROPERTIES LABELS "e2e")

# A killed run resumes to the same final state, bit for bit (SIGKILL at random points).
add_test(NAME dem.kill_and_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/kill_and_resume_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(dem.kill_and_resume PROPERTIES LABELS "e2e" TIMEOUT 300)

# The force-chain snapshot writer (scripts/plot_dem_snapshot.py) on a real frame.
add_test(NAME dem.snapshot_png
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(dem.snapshot_png PROPERTIES LABELS "e2e" TIMEOUT 120)

# The progress line's time left; the steady discharge rate.
add_executable(dem_io_unit_tests progress_test.cpp steady_discharge_test.cpp)
target_link_libraries(dem_io_unit_tests PRIVATE diefill::dem_io GTest::gtest_main diefill_warnings)
gtest_discover_tests(dem_io_unit_tests)
