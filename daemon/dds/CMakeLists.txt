# stlio_dds: typed Cyclone DDS readers and writers over the plain message structs. The generated
# C types (stlio_idl) stay private to this library.
add_library(stlio_dds STATIC
  src/participant.cpp
  src/topic_qos.cpp
  src/wire_ros.cpp
  src/wire_stlio.cpp
  src/wire_livox.cpp
  src/endpoint.cpp
  src/scan_facts.cpp
  src/points_endpoints.cpp
  src/cdr.cpp
)
target_include_directories(stlio_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(stlio_dds PUBLIC stlio_io stlio_core PRIVATE stlio_idl stlio_warnings)
