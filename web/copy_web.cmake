# cmake -DSRC=web -DOUT=build/web "-DFILES=a|b" -P copy_web.cmake
# Copies the dashboard's sources and uPlot's build from node_modules; only what changed is written.
set(uplot_dir "${SRC}/node_modules/uplot/dist")
set(vendor uPlot.iife.min.js uPlot.min.css)
foreach(f IN LISTS vendor)
  if(NOT EXISTS "${uplot_dir}/${f}")
    message(FATAL_ERROR
      "hstsim dashboard: ${uplot_dir}/${f} is missing: the npm packages of web/ are not installed.\n"
      "Run ./dev.sh build (it runs npm ci in web/), or: (cd web && npm ci)")
  endif()
endforeach()
string(REPLACE "|" ";" files "${FILES}")
foreach(f IN LISTS files)
  get_filename_component(dir "${OUT}/${f}" DIRECTORY)
  file(MAKE_DIRECTORY "${dir}")
  file(COPY_FILE "${SRC}/${f}" "${OUT}/${f}" ONLY_IF_DIFFERENT)
endforeach()
file(MAKE_DIRECTORY "${OUT}/vendor")
foreach(f IN LISTS vendor)
  file(COPY_FILE "${uplot_dir}/${f}" "${OUT}/vendor/${f}" ONLY_IF_DIFFERENT)
endforeach()
