add_executable(runtime_tests headless_run_test.cpp history_store_test.cpp pacer_test.cpp plugin_params_offer_test.cpp
  session_stepper_test.cpp sim_runner_compare_test.cpp sim_scheduler_test.cpp
  sim_runner_test.cpp)
target_link_libraries(runtime_tests PRIVATE hstsim_runtime GTest::gtest_main hstsim_warnings)
target_include_directories(runtime_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/engine)
# A plugin law with a parameter its set_param may refuse (tests/plugins/tunable.c), for the
# two-phase gain update of a comparison.
target_link_libraries(runtime_tests PRIVATE hstsim_plugin)
target_compile_definitions(runtime_tests PRIVATE TUNABLE_PLUGIN="$<TARGET_FILE:test_tunable>")
add_dependencies(runtime_tests test_tunable)
gtest_discover_tests(runtime_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS runtime)
