# stlio_yaml: the strict YAML map shared by scenario and sensor-config parsing.
stlio_add_test(test_yaml SOURCES test_strict_map.cpp LIBS stlio_yaml)
