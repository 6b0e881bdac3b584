# Small plugin control laws for the tests of the loader and of the engine's plugin path (built
# as the user builds one: a MODULE library against engine/plugin/hstsim_controller.h).
enable_language(C)
foreach(law discrete_counter discrete_pid non_finite wrong_abi no_entry pid_diagnostics abi_v1_counter tunable)
  add_library(test_${law} MODULE ${law}.c)
  target_include_directories(test_${law} PRIVATE ${PROJECT_SOURCE_DIR}/engine/plugin)
  target_compile_options(test_${law} PRIVATE -std=c99 -Wall -Wextra -Werror)
endforeach()
# One library per way of declaring diagnostic channels wrongly (bad_diagnostics.c).
foreach(way 1 2 3 4 5)
  add_library(test_bad_diagnostics_${way} MODULE bad_diagnostics.c)
  target_include_directories(test_bad_diagnostics_${way} PRIVATE ${PROJECT_SOURCE_DIR}/engine/plugin)
  target_compile_options(test_bad_diagnostics_${way} PRIVATE -std=c99 -Wall -Wextra -Werror)
  target_compile_definitions(test_bad_diagnostics_${way} PRIVATE BAD_DIAGNOSTICS=${way})
endforeach()
