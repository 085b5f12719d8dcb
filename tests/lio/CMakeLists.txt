# The estimator (core) against the simulator's ground truth.
stlio_add_test(test_lio
  SOURCES test_propagation.cpp test_undistort.cpp test_iekf.cpp test_lio_sequence.cpp
          test_lio_scan_order.cpp test_lio_faults.cpp
  LIBS stlio_core stlio_sim stlio_io stlio_eval_metrics)
