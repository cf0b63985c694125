add_executable(io_tests hdf5_test.cpp atomic_write_test.cpp output_folder_test.cpp duration_text_test.cpp)
target_link_libraries(io_tests PRIVATE diefill::io GTest::gtest_main diefill_warnings)
gtest_discover_tests(io_tests PROPERTIES LABELS "unit")

# A full disk (tmpfs) or a file-size limit mid-run: reported with the path, no
# truncated file under a final name, and the run goes on once given room.
add_test(NAME io.full_disk
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/full_disk_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(io.full_disk PROPERTIES LABELS "e2e" TIMEOUT 120 SKIP_RETURN_CODE 77)
