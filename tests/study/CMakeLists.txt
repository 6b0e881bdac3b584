# Campaigns (server/study): the draws, the design, the directory's life, the summary and the
# plots (PNGs decoded with the renderer tests' libpng reader).
add_executable(study_tests
  campaign_compare_test.cpp
  campaign_design_test.cpp
  campaign_directory_test.cpp
  campaign_plots_test.cpp
  campaign_summary_test.cpp
  counter_rng_test.cpp
  distribution_test.cpp
  results_mat_test.cpp
  results_table_test.cpp
  scenario_path_test.cpp
  slurm_array_test.cpp
  tune_test.cpp
)
target_link_libraries(study_tests PRIVATE hstsim_study hstsim_test_png PkgConfig::MATIO GTest::gtest_main hstsim_warnings)
target_include_directories(study_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/render)
gtest_discover_tests(study_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS study)

# The worker pool on its own, labelled `runtime` too so that the ThreadSanitizer run covers it.
add_executable(study_scheduler_tests sample_scheduler_test.cpp)
target_link_libraries(study_scheduler_tests PRIVATE hstsim_study GTest::gtest_main hstsim_warnings)
# One ctest entry for the whole binary: gtest_discover_tests flattens a list-valued property into
# "LABELS study runtime", which labelled these tests study only, and the TSan run (-L runtime)
# skipped them.
add_test(NAME study_scheduler_tests COMMAND study_scheduler_tests)
set_tests_properties(study_scheduler_tests PROPERTIES LABELS "study;runtime" TIMEOUT 300)
