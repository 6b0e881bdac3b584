# Campaigns (server/study): the draws, the design, the worker pool, the directory's life,
# the summary and the plots (PNGs decoded with the renderer tests' libpng support).
add_executable(study_tests
  campaign_design_test.cpp
  campaign_directory_test.cpp
  campaign_plots_test.cpp
  campaign_summary_test.cpp
  counter_rng_test.cpp
  distribution_test.cpp
  results_table_test.cpp
  sample_scheduler_test.cpp
  scenario_path_test.cpp
)
target_link_libraries(study_tests PRIVATE hstsim_study hstsim_test_png GTest::gtest_main hstsim_warnings)
target_include_directories(study_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/render)
gtest_discover_tests(study_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS study)
