add_subdirectory(engine)
if(HSTSIM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
