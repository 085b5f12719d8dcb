# stlio-record: the daemon's DDS outputs into stlio-run's output folder.
find_package(CLI11 REQUIRED)
add_library(stlio_record STATIC record.cpp map_follower.cpp)
target_include_directories(stlio_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(stlio_record PUBLIC stlio_dds stlio_run
                                   PRIVATE nlohmann_json::nlohmann_json stlio_warnings)
add_executable(stlio-record stlio_record_main.cpp)
target_link_libraries(stlio-record PRIVATE stlio_record CLI11::CLI11 stlio_warnings stlio_cpu_check)
