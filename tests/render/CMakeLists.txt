# The renderer's tests decode the PNGs with libpng and check pixels against the layout's own
# data-to-pixel mapping. Each test runs in its own process (gtest_discover_tests), so each
# creates one GL context, as the server does.
find_package(PNG REQUIRED)
# The PNG reader of the pixel tests (libpng, independent of the renderer's encoder), shared with
# tests/snapshot and tests/study.
add_library(hstsim_test_png STATIC png_image.cpp)
target_link_libraries(hstsim_test_png PUBLIC hstsim_render PNG::PNG PRIVATE hstsim_warnings)
add_executable(render_tests
  axis_ticks_test.cpp
  column_decimation_test.cpp
  compare_figure_test.cpp
  curve_placement_test.cpp
  golden_image_test.cpp
  marker_series_test.cpp
  profile_strip_test.cpp
  renderer_test.cpp
  snapshot_look_test.cpp
  tick_label_test.cpp
  track_figure_test.cpp
)
target_link_libraries(render_tests PRIVATE hstsim_render hstsim_codec hstsim_test_png GTest::gtest_main hstsim_warnings)
target_compile_definitions(render_tests PRIVATE HSTSIM_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/assets/golden")
include(GoogleTest)
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render)
