# libFuzzer targets (clang; configure with the "fuzz" preset). Each runs in CI for about a
# minute from the committed seed corpus (tests/fuzz/corpus/<target>); see tests/fuzz/run.sh.
foreach(target scenario_codec ws_command http_request)
  add_executable(${target}_fuzz ${target}_fuzz.cpp)
  target_link_libraries(${target}_fuzz PRIVATE hstsim_api hstsim_warnings)
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()
