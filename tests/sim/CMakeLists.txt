stlio_add_test(test_sim
  SOURCES test_shapes.cpp test_trajectory_imu.cpp test_scenario.cpp test_sim_output.cpp
  LIBS stlio_sim stlio_io)
