# The dashboard end to end: the real `hstsim serve` on 127.0.0.1, the page in headless Chromium
# (Debian's /usr/bin/chromium, driven by playwright-core from web/node_modules). Writes screenshots
# and the measured frame rate into this build folder.
find_program(HSTSIM_NODE node)
if(NOT HSTSIM_NODE)
  set(HSTSIM_NODE node)  # the test then fails saying node is missing, rather than vanishing
endif()
set(HSTSIM_CHROMIUM /usr/bin/chromium CACHE FILEPATH "Chromium for the dashboard e2e test")

add_test(NAME dashboard_e2e
  COMMAND ${HSTSIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_e2e.test.mjs
          $<TARGET_FILE:hstsim> ${PROJECT_BINARY_DIR}/web ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dashboard_e2e PROPERTIES
  TIMEOUT 240
  LABELS web
  # Alone on the machine: it measures the page's frame rate.
  RUN_SERIAL TRUE
  ENVIRONMENT "HSTSIM_WEB_DIR=${PROJECT_SOURCE_DIR}/web;HSTSIM_CHROMIUM=${HSTSIM_CHROMIUM}")
