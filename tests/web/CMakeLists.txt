# The dashboard end to end: the real `hstsim serve` on 127.0.0.1, the page in headless Chromium
# (Debian's /usr/bin/chromium, driven by playwright-core from web/node_modules). Writes screenshots
# and the page's redraw rate at 100x (information, not pass/fail: tests/bench/dashboard_rate.mjs
# measures it) into this build folder.
set(HSTSIM_CHROMIUM /usr/bin/chromium CACHE FILEPATH "Chromium for the dashboard e2e test")

add_test(NAME dashboard_e2e
  COMMAND ${HSTSIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_e2e.test.mjs
          $<TARGET_FILE:hstsim> ${PROJECT_BINARY_DIR}/web ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dashboard_e2e PROPERTIES
  TIMEOUT 240
  LABELS web
  # Alone on the machine: a browser and a server at 100x on two cores, with waits that have patience
  # but not without bound, and the rate it prints as information is only worth reading then.
  RUN_SERIAL TRUE
  ENVIRONMENT "HSTSIM_WEB_DIR=${PROJECT_SOURCE_DIR}/web;HSTSIM_CHROMIUM=${HSTSIM_CHROMIUM}")

# The same story through Debian's nginx with the example config (docker/nginx/hstsim.conf), TLS,
# and hstsim under --base-path /hstsim/ (tests/proxy/nginx_proxy.py starts and stops nginx).
add_test(NAME dashboard_e2e_nginx
  COMMAND ${HSTSIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_e2e.test.mjs
          $<TARGET_FILE:hstsim> ${PROJECT_BINARY_DIR}/web ${CMAKE_CURRENT_BINARY_DIR}/nginx --through-nginx)
set_tests_properties(dashboard_e2e_nginx PROPERTIES
  TIMEOUT 240
  LABELS "web;proxy"
  RUN_SERIAL TRUE
  ENVIRONMENT "HSTSIM_WEB_DIR=${PROJECT_SOURCE_DIR}/web;HSTSIM_CHROMIUM=${HSTSIM_CHROMIUM}")

# The page's modules without the DOM, each alone in Node (no browser), as dashboard_<module>:
#   compare_runs  a comparison's runs from batches in either /ws encoding, their histories, their states
#   ride_panel    the energy, jerk and next-stop cells of a run's metrics
#   session       which session an address names, its token kept by the browser, steer or watch,
#                 the watch-only link, creating a session
#   view_model    the live window's gliding edge, the zoom, the view's label, the mode bands and
#                 fault markers, when a frame redraws, what an event makes the page read again,
#                 the stream's counters
#   trace_cache   which /api/trace answers the frozen views ask for and when, which are drawn, the
#                 range and store of each frame, a download's query
#   live_history  the history replacing the store, the batches before it put back, its generation
#   pacing        the debounced refreshes and the throttled tables
#   page_model    the page's state changed through its functions: a state, a full state, the faults,
#                 the events, the view; the status line, mode bands and markers from it
#   fault_form    the fault command's body from the form, its refusals by field, the list's rows
#   gain_form     which gain inputs are edits, what they show, the gains command's body
#   scenario_form the scenario command of a preset, a file, a controller reload; whose controller shows
#   store         the rows a view hands the plots: as they are when few, else each bucket's extremes
#   chart_options a chart's series, axes and scales from its panel, the tick labels, a drag's range
#   line_geometry the line strip's elevation profile, its axes' ranges, the km axis' steps
#   link_state    the batches lost between those that arrived, the waits before reconnecting
foreach(module compare_runs ride_panel session view_model trace_cache live_history pacing page_model fault_form
        gain_form scenario_form store chart_options line_geometry link_state)
  add_test(NAME dashboard_${module}
    COMMAND ${HSTSIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/${module}.test.mjs ${PROJECT_SOURCE_DIR}/web)
  set_tests_properties(dashboard_${module} PROPERTIES TIMEOUT 30 LABELS web)
endforeach()

# web/js/meta.js alone in Node: the selects' choices, the inputs' limits and the snapshot's query
# built from GET /api/meta, as the generated OpenAPI document pins that answer.
add_test(NAME dashboard_meta
  COMMAND ${HSTSIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/meta.test.mjs ${PROJECT_SOURCE_DIR}/web ${PROJECT_BINARY_DIR}/server/openapi.json)
set_tests_properties(dashboard_meta PROPERTIES TIMEOUT 30 LABELS web)
