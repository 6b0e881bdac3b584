# hstsim behind Debian's nginx with the project's example config (docker/nginx/hstsim.conf), TLS
# with a certificate made by the test: REST and the WebSocket with Python clients here; the
# dashboard through the same proxy is tests/web's dashboard_e2e_nginx.
add_test(NAME nginx_proxy COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/nginx_proxy_test.py $<TARGET_FILE:hstsim>)
set_tests_properties(nginx_proxy PROPERTIES LABELS "server;proxy" TIMEOUT 120)
# Three hstsim processes (--instance b1..b3, --no-root-session) behind nginx with the sessions
# example (docker/nginx/hstsim-sessions.conf): each session's REST, WebSocket and Foxglove traffic
# checked against the process that holds it, asked directly; then one process stopped.
add_test(NAME nginx_sessions COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/nginx_sessions_test.py $<TARGET_FILE:hstsim>)
set_tests_properties(nginx_sessions PROPERTIES LABELS "server;proxy" TIMEOUT 120)
