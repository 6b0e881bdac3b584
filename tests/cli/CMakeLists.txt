# The binary as a user calls it: `hstsim run`, `hstsim snapshot`, `hstsim batch`, `tune` and
# `batch-merge` (exit status, one-line errors, the files written, signals, a terminal). What they
# run is tested directly in tests/runtime, tests/codec, tests/snapshot and tests/study; these
# check the wiring.
add_executable(cli_tests batch_command_test.cpp binary_modules_test.cpp plugin_command_test.cpp plugin_diagnostics_test.cpp
                         every_steps_test.cpp run_command_test.cpp snapshot_command_test.cpp tune_command_test.cpp)
target_link_libraries(cli_tests PRIVATE hstsim_test_png GTest::gtest_main nlohmann_json::nlohmann_json hstsim_warnings)
target_include_directories(cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/render)
target_compile_definitions(cli_tests PRIVATE HSTSIM_BIN="$<TARGET_FILE:hstsim>" HSTSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cli_tests PRIVATE util)  # forkpty: the progress bar on a terminal
target_link_libraries(cli_tests PRIVATE hstsim_api)  # GET /api/trace's query, the rule --every-steps shares
# The plugins as real libraries of this build: the examples and the test laws (tests/plugins).
target_compile_definitions(cli_tests PRIVATE PID_PLUGIN="$<TARGET_FILE:pid>" SLIDING_MODE_PLUGIN="$<TARGET_FILE:sliding_mode>"
  DISCRETE_COUNTER_PLUGIN="$<TARGET_FILE:test_discrete_counter>" NON_FINITE_PLUGIN="$<TARGET_FILE:test_non_finite>"
  WRONG_ABI_PLUGIN="$<TARGET_FILE:test_wrong_abi>" NO_ENTRY_PLUGIN="$<TARGET_FILE:test_no_entry>"
  PID_DIAGNOSTICS_PLUGIN="$<TARGET_FILE:test_pid_diagnostics>" ABI_V1_COUNTER_PLUGIN="$<TARGET_FILE:test_abi_v1_counter>")
add_dependencies(cli_tests hstsim pid sliding_mode test_discrete_counter test_non_finite test_wrong_abi test_no_entry
  test_pid_diagnostics test_abi_v1_counter)
foreach(way 1 2 3 4 5)
  target_compile_definitions(cli_tests PRIVATE BAD_DIAGNOSTICS_${way}_PLUGIN="$<TARGET_FILE:test_bad_diagnostics_${way}>")
  add_dependencies(cli_tests test_bad_diagnostics_${way})
endforeach()
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)
# The README's campaign over faults with the sliding-mode plugin, its documented command as it stands there.
add_test(NAME readme_plugin_campaign COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readme_plugin_campaign_test.sh
         $<TARGET_FILE:hstsim> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(readme_plugin_campaign PROPERTIES LABELS "plugin;campaign" TIMEOUT 600)
