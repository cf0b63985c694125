# DEM solver tests: unit checks of the contact law and walls (also where walls
# of different sets meet), verification against closed forms (free fall,
# impacts, friction, time step, packing), generation, checkpoints, leak
# detection and the equilibrium end.
add_executable(dem_tests
  contact_law_test.cpp
  walls_test.cpp
  wall_joints_test.cpp
  free_fall_test.cpp
  impact_test.cpp
  friction_test.cpp
  time_step_test.cpp
  generation_test.cpp
  packing_test.cpp
  run_test.cpp
  outflow_test.cpp
  threads_test.cpp
  physics_3d_test.cpp
  periodic_3d_test.cpp
  triangle_walls_test.cpp
  spatial_sort_test.cpp
  hertz_mindlin_test.cpp
  oblique_impact_test.cpp
  wall_motion_test.cpp
  pair_loop_test.cpp
  equilibrium_test.cpp
)
target_link_libraries(dem_tests PRIVATE diefill::dem diefill::dem_io fmt::fmt GTest::gtest_main diefill_warnings)
target_compile_definitions(dem_tests PRIVATE
  DIEFILL_STUDIES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../studies"
  DIEFILL_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../bench")
gtest_discover_tests(dem_tests TEST_PREFIX "dem." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "physics")
