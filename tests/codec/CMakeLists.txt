add_executable(codec_tests columns_frame_test.cpp comparison_test.cpp error_body_test.cpp history_bytes_test.cpp line_codec_test.cpp line_scenario_test.cpp mat_writer_test.cpp preset_fingerprint_test.cpp reference_tables_test.cpp run_report_test.cpp scenario_codec_test.cpp scenario_request_test.cpp session_shape_test.cpp state_bytes_test.cpp text_file_test.cpp trace_csv_test.cpp
                           trace_mat_test.cpp vocabulary_test.cpp)
target_link_libraries(codec_tests PRIVATE hstsim_codec PkgConfig::MATIO GTest::gtest_main hstsim_warnings)
target_include_directories(codec_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/engine)
target_compile_definitions(codec_tests PRIVATE HSTSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(codec_tests DISCOVERY_TIMEOUT 60)
