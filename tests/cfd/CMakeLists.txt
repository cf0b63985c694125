# CFD: case writer unit tests (no OpenFOAM) and the OpenFOAM checks (label
# openfoam; each skips with a message when OpenFOAM is not installed).
set(DIEFILL_CFD_RUNS ${CMAKE_CURRENT_BINARY_DIR}/runs)

add_executable(cfd_case_writer_tests case_writer_test.cpp)
target_link_libraries(cfd_case_writer_tests PRIVATE diefill::cfd_cases diefill::geometry diefill::dem GTest::gtest_main diefill_warnings)
target_compile_definitions(cfd_case_writer_tests PRIVATE DIEFILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           DIEFILL_CFD_RUNS_DIR="${DIEFILL_CFD_RUNS}")
gtest_discover_tests(cfd_case_writer_tests TEST_PREFIX "cfd." PROPERTIES LABELS "unit")

add_test(NAME cli.cfd COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cfd_command_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.cfd PROPERTIES LABELS "e2e")

# The ci-small runs every physics test below reads (each model serially,
# interfoam on 2 processes).
add_test(NAME cfd.run_ci_small
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_ci_small.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR} ${DIEFILL_CFD_RUNS})
set_tests_properties(cfd.run_ci_small PROPERTIES COST 60 LABELS "openfoam;e2e" TIMEOUT 600 SKIP_RETURN_CODE 77
                     FIXTURES_SETUP cfd_ci_small RUN_SERIAL TRUE)

add_test(NAME cfd.broken_case_fails
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cfd_failure_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(cfd.broken_case_fails PROPERTIES LABELS "openfoam;e2e" TIMEOUT 120 SKIP_RETURN_CODE 77)

add_executable(cfd_openfoam_tests openfoam_test.cpp)
target_link_libraries(cfd_openfoam_tests PRIVATE diefill::cfd_cases diefill::geometry GTest::gtest_main diefill_warnings)
target_compile_definitions(cfd_openfoam_tests PRIVATE DIEFILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           DIEFILL_CFD_RUNS_DIR="${DIEFILL_CFD_RUNS}")
gtest_discover_tests(cfd_openfoam_tests TEST_PREFIX "cfd." PROPERTIES LABELS openfoam
                     FIXTURES_REQUIRED cfd_ci_small TIMEOUT 300)
