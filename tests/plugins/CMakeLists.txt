# Small plugin control laws for the tests of the loader and of the engine's plugin path (built
# as the user builds one: a MODULE library against engine/plugin/hstsim_controller.h).
enable_language(C)
foreach(law discrete_counter discrete_pid non_finite wrong_abi no_entry)
  add_library(test_${law} MODULE ${law}.c)
  target_include_directories(test_${law} PRIVATE ${PROJECT_SOURCE_DIR}/engine/plugin)
  target_compile_options(test_${law} PRIVATE -std=c99 -Wall -Wextra -Werror)
endforeach()
