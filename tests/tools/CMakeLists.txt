# What hstsim publishes, checked with the standard tools users run on it: Prometheus' promtool
# and server (Debian prometheus) on /metrics and the shipped scrape configuration.
add_test(NAME metrics_promtool COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/metrics_promtool_test.sh $<TARGET_FILE:hstsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(metrics_promtool PROPERTIES LABELS "server;tools" TIMEOUT 120)
