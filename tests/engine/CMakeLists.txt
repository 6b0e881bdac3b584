add_executable(engine_tests
  command_test.cpp
  divergence_test.cpp
  failure_model_test.cpp
  integrator_test.cpp
  line_closed_loop_test.cpp
  line_modes_test.cpp
  line_reference_test.cpp
  line_validation_test.cpp
  lyapunov_test.cpp
  naive_agreement_test.cpp
  paper_claims_test.cpp
  position_mode_test.cpp
  sample_test.cpp
  sine_bank_test.cpp
  reference_profile_test.cpp
  refusal_test.cpp
  ride_metrics_test.cpp
  traction_limits_test.cpp
)
target_link_libraries(engine_tests PRIVATE hstsim_engine GTest::gtest_main hstsim_warnings)
target_include_directories(engine_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/bench)
include(GoogleTest)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)
