# End-to-end tests of the diefill command as a user runs it.
add_test(NAME cli.check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_command_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.check PROPERTIES LABELS "e2e")
add_test(NAME cli.dem COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_command_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.dem PROPERTIES LABELS "e2e" TIMEOUT 300)
