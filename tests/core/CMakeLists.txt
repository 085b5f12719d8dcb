stlio_add_test(test_core SOURCES test_imu_units.cpp test_imu_init.cpp LIBS stlio_core)
