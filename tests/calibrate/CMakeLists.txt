# diefill calibrate: its measurements against what is known of packings and heaps
# (DEM runs of seconds; the 3D packing about a minute), and how its values reach
# the models. Label "physics" (their tier); scripts/sanitize does not build them
# (too slow under the sanitizers).
add_executable(calibrate_tests calibration_test.cpp)
target_link_libraries(calibrate_tests PRIVATE diefill::calibrate diefill::cfd_cases diefill::geometry
                      nlohmann_json::nlohmann_json GTest::gtest_main diefill_warnings)
target_compile_definitions(calibrate_tests PRIVATE DIEFILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(calibrate_tests TEST_PREFIX "calibrate." PROPERTIES COST 80 LABELS "physics" TIMEOUT 600)
