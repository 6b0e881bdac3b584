# Integration tests over real sockets: a Beast client (test_client), and Python's websockets
# library as an independent client.
add_library(hstsim_test_client STATIC test_client.cpp)
target_link_libraries(hstsim_test_client PUBLIC hstsim_beast PRIVATE hstsim_warnings)

add_executable(server_tests api_vocabulary_test.cpp base_path_test.cpp compare_session_test.cpp connection_deadline_test.cpp export_pool_test.cpp export_replay_test.cpp proxy_headers_test.cpp resilience_test.cpp
                            rest_api_test.cpp scenario_refusal_test.cpp trace_query_test.cpp foxglove_protocol_test.cpp route_table_test.cpp shutdown_test.cpp state_cache_test.cpp
                            session_access_test.cpp sessions_test.cpp stream_broadcaster_test.cpp tick_delivery_test.cpp
                            websocket_answer_order_test.cpp websocket_test.cpp)
target_link_libraries(server_tests PRIVATE hstsim_http hstsim_test_client hstsim_version PkgConfig::MATIO GTest::gtest_main hstsim_warnings)
target_compile_definitions(server_tests PRIVATE HSTSIM_BIN="$<TARGET_FILE:hstsim>" HSTSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(server_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/runtime  # manual_clock.hpp
                                                ${PROJECT_SOURCE_DIR}/tests/engine)  # paper_cases.hpp
add_dependencies(server_tests hstsim pid)
target_compile_definitions(server_tests PRIVATE PID_PLUGIN="$<TARGET_FILE:pid>")  # a real library the server must not open
gtest_discover_tests(server_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS server)

# The OpenAPI document against the server: every answer validated against its schema (Debian's
# python3-jsonschema), strictly, so that the document cannot fall behind.
add_test(NAME openapi_conformance COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/openapi_conformance_test.py $<TARGET_FILE:hstsim>)
set_tests_properties(openapi_conformance PROPERTIES LABELS server TIMEOUT 60)

add_test(NAME python_websockets_client COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_client_test.py $<TARGET_FILE:hstsim>)
set_tests_properties(python_websockets_client PROPERTIES LABELS server TIMEOUT 60)

# Autobahn-style WebSocket conformance from raw frames; and the same run against a server
# started with an over-large message limit, which must fail exactly its two oversize cases (9.1,
# 9.2) and pass every other one: a server that never started, or that fails anything else, fails
# this test too.
add_executable(ws_conformance ws_conformance.cpp)
target_link_libraries(ws_conformance PRIVATE hstsim_warnings)
add_test(NAME ws_conformance COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_conformance.sh $<TARGET_FILE:hstsim> $<TARGET_FILE:ws_conformance>)
add_test(NAME ws_conformance_detects_a_broken_limit
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_conformance.sh $<TARGET_FILE:hstsim> $<TARGET_FILE:ws_conformance>
                 --expect-fail 9.1,9.2 --ws-max-message 16777216)
set_tests_properties(ws_conformance ws_conformance_detects_a_broken_limit PROPERTIES LABELS server TIMEOUT 120)

add_test(NAME scripted_control_example COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/example_script_test.sh $<TARGET_FILE:hstsim>)
set_tests_properties(scripted_control_example PROPERTIES LABELS server TIMEOUT 60)

# hstsim serve --controllers: plugin laws offered by name, tuned live over REST and Foxglove.
# Built with server_tests, so that every preset that builds the server's tests (tsan names its
# targets) has the libraries this test serves.
add_dependencies(server_tests test_tunable test_wrong_abi test_no_entry)
add_test(NAME served_plugins COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/served_plugins_test.py $<TARGET_FILE:hstsim>
  $<TARGET_FILE:pid> $<TARGET_FILE:test_tunable> $<TARGET_FILE:test_wrong_abi> $<TARGET_FILE:test_no_entry>)
set_tests_properties(served_plugins PROPERTIES LABELS server TIMEOUT 90)
