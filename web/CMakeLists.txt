# web/: the dashboard's static files, copied with uPlot (from npm, web/package-lock.json) into
# ${PROJECT_BINARY_DIR}/web, the folder `hstsim serve` serves by default (HSTSIM_WEB_ROOT in
# server/CMakeLists.txt). No bundler: plain ES modules plus uPlot's IIFE build.
# node_modules comes from `npm ci` in web/ (./dev.sh runs it); the copy fails with a clear message
# when it is missing, at build time, so installing it needs no re-configure.

file(GLOB HSTSIM_WEB_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/index.html
     ${CMAKE_CURRENT_SOURCE_DIR}/favicon.svg
     ${CMAKE_CURRENT_SOURCE_DIR}/css/*.css
     ${CMAKE_CURRENT_SOURCE_DIR}/js/*.js)
list(JOIN HSTSIM_WEB_FILES "|" HSTSIM_WEB_FILES_ARG)

add_custom_target(hstsim_web ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/web
          "-DFILES=${HSTSIM_WEB_FILES_ARG}" -P ${CMAKE_CURRENT_SOURCE_DIR}/copy_web.cmake
  COMMENT "Dashboard files -> ${PROJECT_BINARY_DIR}/web"
  VERBATIM)
