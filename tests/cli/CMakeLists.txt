# End-to-end tests of the diefill command as a user runs it.
add_test(NAME cli.check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_command_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.check PROPERTIES LABELS "e2e")
add_test(NAME cli.dem COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_command_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.dem PROPERTIES LABELS "e2e" TIMEOUT 300)
add_test(NAME cli.sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_command_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.sweep PROPERTIES LABELS "e2e" TIMEOUT 300)
add_test(NAME cli.sweep_errors COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_errors_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.sweep_errors PROPERTIES LABELS "e2e" TIMEOUT 120)
add_test(NAME cli.sweep_fit COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_fit_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.sweep_fit PROPERTIES LABELS "unit" TIMEOUT 120)
add_test(NAME cli.sweep_report COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_report_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.sweep_report PROPERTIES LABELS "e2e" TIMEOUT 120)

# Beverloo's law fitted to synthetic discharge rates (scripts/beverloo_fit.py through plot_sweep.py).
add_test(NAME cli.beverloo_fit COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/beverloo_fit_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.beverloo_fit PROPERTIES LABELS "unit" TIMEOUT 120)
# A CI-size sweep of studies/hopper-discharge.toml over the outlet width, end to end.
add_test(NAME cli.discharge_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/discharge_sweep_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.discharge_sweep PROPERTIES LABELS "e2e" TIMEOUT 300)
# A narrow outlet that arches (clogged) and the study's 6 d one that flows, 600 disks each.
add_test(NAME cli.discharge_clog COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/discharge_clog_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.discharge_clog PROPERTIES LABELS "e2e" TIMEOUT 120)
# powder.fill.from: a run started from another's last frame, counted by check, pinned on resume.
add_test(NAME cli.fill_from COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fill_from_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.fill_from PROPERTIES LABELS "e2e" TIMEOUT 120)
