# Baselines that every estimator must beat, built on core/ and the io edge.
find_package(CLI11 REQUIRED)
add_executable(stlio-deadreckon stlio_deadreckon_main.cpp)
target_link_libraries(stlio-deadreckon PRIVATE stlio_core stlio_io CLI11::CLI11 stlio_warnings stlio_cpu_check)
