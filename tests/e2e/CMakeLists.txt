# COST: a test's seconds on a 2-core machine, where it is long. ctest -j starts
# the costliest first; a fresh clone has no timings of its own, and the long
# tests, started last by their numbers, would run alone at the end.
# The whole study end to end (needs OpenFOAM): every stage, metrics, plots, report.
add_test(NAME e2e.study_ci_small COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(e2e.study_ci_small PROPERTIES COST 200 LABELS "openfoam;e2e" TIMEOUT 900 SKIP_RETURN_CODE 77)

# A feed-shoe sweep: the fill ratio falls as the shoe's speed rises; a feed-shoe run resumes bit for bit.
add_test(NAME e2e.feed_shoe COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/feed_shoe_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(e2e.feed_shoe PROPERTIES LABELS "e2e" TIMEOUT 300)

# The feed-shoe study end to end: CFD skipped with its reason, or (OpenFOAM) run from the shoe's powder
# column at rest over the opening; the report's Feed shoe section either way.
add_test(NAME e2e.feed_shoe_study COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/feed_shoe_study_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR} dem)
set_tests_properties(e2e.feed_shoe_study PROPERTIES COST 35 LABELS "e2e" TIMEOUT 300)
add_test(NAME e2e.feed_shoe_column COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/feed_shoe_study_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR} column)
set_tests_properties(e2e.feed_shoe_column PROPERTIES COST 50 LABELS "openfoam;e2e" TIMEOUT 300 SKIP_RETURN_CODE 77)

# --sensitivity: the CFD again at half the cell size and half the time step, compared and reported.
add_test(NAME e2e.sensitivity COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sensitivity_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(e2e.sensitivity PROPERTIES COST 140 LABELS "openfoam;e2e" TIMEOUT 600 SKIP_RETURN_CODE 77)

# A study killed (SIGKILL) and interrupted (SIGINT) at random moments, then rerun, equals one never interrupted.
add_test(NAME e2e.interrupted_study COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupted_study_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(e2e.interrupted_study PROPERTIES COST 120 LABELS "openfoam;e2e" TIMEOUT 600 SKIP_RETURN_CODE 77)

# cmake --install and cpack -G DEB: the installed diefill finds its scripts without the source tree.
add_test(NAME e2e.install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(e2e.install PROPERTIES LABELS "e2e" TIMEOUT 300)

# compare on snapped slanted-wall meshes, 2D and 3D: the CFD's masses and coverage are the mesh's.
add_test(NAME e2e.slanted_compare COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slanted_compare_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(e2e.slanted_compare PROPERTIES COST 90 LABELS "openfoam;e2e" TIMEOUT 600 SKIP_RETURN_CODE 77)

# ci-small by DieFill and by its exported LAMMPS and LIGGGHTS decks: the same packing and wall load,
# and one impact's restitution in each (skips without lmp and liggghts).
add_test(NAME e2e.engines_cross_check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/engines_cross_check_test.sh $<TARGET_FILE:diefill> ${PROJECT_SOURCE_DIR})
set_tests_properties(e2e.engines_cross_check PROPERTIES COST 35 LABELS "e2e" TIMEOUT 600 SKIP_RETURN_CODE 77)
