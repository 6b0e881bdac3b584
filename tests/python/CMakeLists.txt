# The Python module's tests: pytest under Debian's interpreter (the one the module is built
# for), against the module, the hstsim binary and the test plugins of this build.
add_test(NAME python_module COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_module PROPERTIES
  LABELS python
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;HSTSIM_BIN=$<TARGET_FILE:hstsim>;HSTSIM_DISCRETE_PID=$<TARGET_FILE:test_discrete_pid>;HSTSIM_SLIDING_MODE=$<TARGET_FILE:sliding_mode>")
