# The hstsim Python module: pybind11 over the engine, the codec and the campaign runner (not the
# renderer: hstsim.batch draws no plots), as the server adapts them.
# The static libraries it links go into a shared object, hence position-independent code. The
# binary is a PIE already; -fno-semantic-interposition keeps what -fPIC alone would take from it
# (inlining and direct calls of the libraries' own functions), as a PIE has them.
set(HSTSIM_PYTHON_LIBS hstsim_engine hstsim_runtime hstsim_plugin hstsim_codec hstsim_campaign)
set_target_properties(${HSTSIM_PYTHON_LIBS} PROPERTIES POSITION_INDEPENDENT_CODE ON)
foreach(lib ${HSTSIM_PYTHON_LIBS})
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()
pybind11_add_module(hstsim_python MODULE hstsim_module.cpp python_batch.cpp python_law.cpp python_run.cpp)
target_link_libraries(hstsim_python PRIVATE hstsim_campaign hstsim_plugin Python::NumPy hstsim_version hstsim_warnings)
set_target_properties(hstsim_python PROPERTIES OUTPUT_NAME hstsim LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
