find_package(benchmark REQUIRED)
add_executable(engine_bench engine_bench.cpp)
target_link_libraries(engine_bench PRIVATE hstsim_codec hstsim_plugin benchmark::benchmark hstsim_warnings)
target_compile_definitions(engine_bench PRIVATE PID_PLUGIN="$<TARGET_FILE:pid>")
add_dependencies(engine_bench pid)
target_include_directories(engine_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Snapshot rendering (tests/bench/render_compare.sh compares it with matplotlib).
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE hstsim_render hstsim_codec benchmark::benchmark hstsim_warnings)

# WebSocket fan-out load generator (tests/bench/server_load.sh).
add_executable(ws_load ws_load.cpp)
target_link_libraries(ws_load PRIVATE hstsim_beast hstsim_warnings)

# Campaign throughput: the speed-up over --jobs 1 and the overhead over the single runs.
add_executable(campaign_bench campaign_bench.cpp)
target_link_libraries(campaign_bench PRIVATE hstsim_study benchmark::benchmark hstsim_warnings)

# The yardstick for REST throughput (tests/bench/rest_compare.sh): a minimal Beast server on the
# same Beast build, answering 1 KiB from memory.
add_executable(minimal_http_server minimal_http_server.cpp)
target_link_libraries(minimal_http_server PRIVATE hstsim_beast hstsim_warnings)

# A keep-alive GET load for where wrk is not installed (the machine without the bench group).
add_executable(http_get_load http_get_load.cpp)
target_link_libraries(http_get_load PRIVATE Threads::Threads hstsim_warnings)
