# The live stream in Foxglove: the official client (npm @foxglove/ws-protocol over npm ws, from
# web/node_modules) against the real `hstsim serve`.
add_test(NAME foxglove_live
         COMMAND ${HSTSIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/foxglove_live.test.mjs $<TARGET_FILE:hstsim>)
set_tests_properties(foxglove_live PROPERTIES LABELS server TIMEOUT 120
                     ENVIRONMENT "HSTSIM_WEB_DIR=${PROJECT_SOURCE_DIR}/web")
