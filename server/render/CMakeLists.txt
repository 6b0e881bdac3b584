# server/render: the track plot drawn off-screen with OpenGL (OSMesa, or EGL surfaceless), text
# through FreeType, PNG through libpng. The engine does not know this library; only
# track_figure.cpp reads engine types (to turn a run into a Figure).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL IMPORTED_TARGET egl)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
find_package(ZLIB REQUIRED)
find_path(HSTSIM_GLCOREARB_DIR GL/glcorearb.h REQUIRED DOC "GL/glcorearb.h (Debian package libgl-dev)")

# The panel names and the look of a snapshot, without OpenGL: the API library checks the
# snapshot query with them.
add_library(hstsim_track_panels STATIC snapshot_look.cpp track_panels.cpp)
target_include_directories(hstsim_track_panels PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hstsim_track_panels PRIVATE hstsim_warnings)

add_library(hstsim_render STATIC
  axis_ticks.cpp
  column_decimation.cpp
  draw_list.cpp
  egl_context.cpp
  figure_layout.cpp
  figure_painter.cpp
  font_atlas.cpp
  gl_api.cpp
  gl_renderer.cpp
  osmesa_context.cpp
  png_encoder.cpp
  theme_style.cpp
  track_figure.cpp
)
target_include_directories(hstsim_render PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${HSTSIM_GLCOREARB_DIR})
# Position-independent: the render module (server/module/) holds it.
set_target_properties(hstsim_render hstsim_track_panels PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(hstsim_render
  PUBLIC hstsim_engine hstsim_track_panels
  PRIVATE PkgConfig::OSMESA PNG::PNG Freetype::Freetype ZLIB::ZLIB hstsim_warnings)
if(EGL_FOUND)
  target_link_libraries(hstsim_render PRIVATE PkgConfig::EGL)
  target_compile_definitions(hstsim_render PRIVATE HSTSIM_HAVE_EGL)
else()
  message(STATUS "hstsim_render: EGL not found (libegl-dev); only the OSMesa back end is built")
endif()
set(HSTSIM_FONT_DIR "/usr/share/fonts/truetype/dejavu" CACHE PATH "Directory of DejaVuSans.ttf (fonts-dejavu-core)")
target_compile_definitions(hstsim_render PRIVATE HSTSIM_FONT_DIR="${HSTSIM_FONT_DIR}")
