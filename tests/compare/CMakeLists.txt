add_executable(compare_tests cell_mapping_test.cpp damaged_frames_test.cpp engine_dump_test.cpp grid_fields_test.cpp
                             kinetic_closures_test.cpp
                             metrics_test.cpp)
target_link_libraries(compare_tests PRIVATE diefill::compare diefill::geometry diefill::io nlohmann_json::nlohmann_json
                      GTest::gtest_main diefill_warnings)
target_compile_definitions(compare_tests PRIVATE DIEFILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(compare_tests PROPERTIES LABELS "unit")

# The VTK reader on real OpenFOAM cases (serial and decomposed).
add_executable(compare_openfoam_tests openfoam_reader_test.cpp)
target_link_libraries(compare_openfoam_tests PRIVATE diefill::compare GTest::gtest diefill_warnings)
add_test(NAME compare.openfoam_reader
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/openfoam_reader_test.sh $<TARGET_FILE:diefill>
                 $<TARGET_FILE:compare_openfoam_tests> ${PROJECT_SOURCE_DIR}/studies/ci-small.toml)
set_tests_properties(compare.openfoam_reader PROPERTIES LABELS "openfoam" TIMEOUT 300 SKIP_RETURN_CODE 77)

# The kinetic model's particle pressure against the weight of a bed it settled
# (runs twoPhaseEulerFoam, about half a minute; skips without OpenFOAM).
add_executable(compare_kinetic_statics_tests kinetic_statics_test.cpp)
target_link_libraries(compare_kinetic_statics_tests PRIVATE diefill::compare diefill::cfd_cases diefill::geometry
                      GTest::gtest_main diefill_warnings)
target_compile_definitions(compare_kinetic_statics_tests PRIVATE DIEFILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(compare_kinetic_statics_tests TEST_PREFIX "compare." PROPERTIES COST 70 LABELS "openfoam" TIMEOUT 300)

# The dump lines run in LAMMPS and LIGGGHTS on a bed at rest (1 and 2 MPI ranks), read
# back against statics; no OpenFOAM. A few seconds; skips without lmp, liggghts or mpirun.
add_executable(compare_engine_statics_tests engine_statics_test.cpp)
target_link_libraries(compare_engine_statics_tests PRIVATE diefill::compare diefill::engines diefill::geometry fmt::fmt
                      GTest::gtest_main diefill_warnings)
target_compile_definitions(compare_engine_statics_tests PRIVATE DIEFILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(compare_engine_statics_tests TEST_PREFIX "compare." PROPERTIES LABELS "physics" TIMEOUT 120
                     SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
