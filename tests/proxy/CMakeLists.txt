# hstsim behind Debian's nginx with the project's example config (docker/nginx/hstsim.conf), TLS
# with a certificate made by the test: REST and the WebSocket with Python clients here; the
# dashboard through the same proxy is tests/web's dashboard_e2e_nginx.
add_test(NAME nginx_proxy COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/nginx_proxy_test.py $<TARGET_FILE:hstsim>)
set_tests_properties(nginx_proxy PROPERTIES LABELS "server;proxy" TIMEOUT 120)
