# The edges: file formats and offline tools. Each subfolder is one static library plus its programs.
add_subdirectory(io)
add_subdirectory(yaml)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(baseline)
add_subdirectory(run)
add_subdirectory(replay)
add_subdirectory(record)
