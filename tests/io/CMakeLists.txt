add_executable(io_tests hdf5_test.cpp atomic_write_test.cpp)
target_link_libraries(io_tests PRIVATE diefill::io GTest::gtest_main diefill_warnings)
gtest_discover_tests(io_tests PROPERTIES LABELS "unit")
