stlio_add_test(test_core SOURCES test_imu_units.cpp LIBS stlio_core)
