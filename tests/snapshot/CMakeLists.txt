# server/snapshot called directly: the recording of `hstsim snapshot`, the render service of
# `hstsim serve`, atomic files. The render-service tests draw with OSMesa and decode the PNG with
# the renderer tests' libpng reader; each test runs in its own process (one GL context each).
add_executable(snapshot_tests atomic_file_test.cpp render_service_test.cpp track_recording_test.cpp)
target_link_libraries(snapshot_tests PRIVATE hstsim_snapshot hstsim_test_png GTest::gtest_main hstsim_warnings)
target_include_directories(snapshot_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/engine ${PROJECT_SOURCE_DIR}/tests/render)
gtest_discover_tests(snapshot_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render)
# A plugin law with diagnostic channels (tests/plugins/pid_diagnostics.c) for their panels.
target_link_libraries(snapshot_tests PRIVATE hstsim_plugin)
target_compile_definitions(snapshot_tests PRIVATE PID_DIAGNOSTICS_PLUGIN="$<TARGET_FILE:test_pid_diagnostics>")
add_dependencies(snapshot_tests test_pid_diagnostics)
