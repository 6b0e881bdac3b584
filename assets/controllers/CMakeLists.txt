# The example control laws of README.md here, built as plugins hstsim loads with
# --controller plugin:FILE (libpid.so, libsliding_mode.so in this directory of the build).
enable_language(C)
foreach(law pid sliding_mode)
  add_library(${law} MODULE ${law}.c)
  target_include_directories(${law} PRIVATE ${PROJECT_SOURCE_DIR}/engine/plugin)
  target_compile_options(${law} PRIVATE -std=c99 -Wall -Wextra -Werror)
  target_link_libraries(${law} PRIVATE m)
endforeach()
