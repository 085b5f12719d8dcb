# stlio-replay: a recording's IMU and point clouds onto DDS (paced or flow-controlled).
find_package(CLI11 REQUIRED)
add_executable(stlio-replay stlio_replay_main.cpp replay.cpp recording.cpp)
target_link_libraries(stlio-replay PRIVATE stlio_dds stlio_run CLI11::CLI11 stlio_warnings stlio_cpu_check)
