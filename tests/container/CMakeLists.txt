# The container image built with podman and checked for real (docker/build_and_check.sh). It
# builds the whole image, minutes on 2 cores, so it runs only when asked:
#   HSTSIM_CONTAINER_TEST=1 ctest --preset release -L container     (or ./dev.sh container)
# and is reported as skipped otherwise.
add_test(NAME container_image
  COMMAND ${PROJECT_SOURCE_DIR}/docker/build_and_check.sh --if-enabled --hstsim $<TARGET_FILE:hstsim>)
set_tests_properties(container_image PROPERTIES
  LABELS container
  SKIP_RETURN_CODE 77
  TIMEOUT 3600
  RUN_SERIAL TRUE)
