# What hstsim publishes, checked with the standard tools users run on it: Prometheus' promtool
# and server (Debian prometheus) on /metrics and the shipped scrape configuration.
add_test(NAME metrics_promtool COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/metrics_promtool_test.sh $<TARGET_FILE:hstsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(metrics_promtool PROPERTIES LABELS "server;tools" TIMEOUT 120)

# The OpenAPI document under Redocly CLI's recommended rules (npm @redocly/cli, web/node_modules).
add_test(NAME openapi_redocly_lint COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/openapi_lint_test.sh $<TARGET_FILE:hstsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(openapi_redocly_lint PROPERTIES LABELS "server;tools" TIMEOUT 120)

# A client generated from the document (npm openapi-typescript + openapi-fetch, type-checked with
# tsc) drives a real server with the token.
add_test(NAME openapi_generated_client
         COMMAND ${HSTSIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/openapi_client.test.mjs $<TARGET_FILE:hstsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(openapi_generated_client PROPERTIES LABELS "server;tools" TIMEOUT 240)
