add_executable(runtime_tests headless_run_test.cpp history_store_test.cpp pacer_test.cpp session_stepper_test.cpp sim_runner_compare_test.cpp
  sim_scheduler_test.cpp
  sim_runner_test.cpp)
target_link_libraries(runtime_tests PRIVATE hstsim_runtime GTest::gtest_main hstsim_warnings)
target_include_directories(runtime_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/engine)
gtest_discover_tests(runtime_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS runtime)
