# engine/core: the train, the actuators, the controllers, the integrator. Links Eigen, and
# Boost.Math's header-only root finder (crossing_search.cpp, privately).
add_library(hstsim_engine STATIC
  core/closed_loop.cpp
  core/crossing_search.cpp
  core/derived_settings.cpp
  core/failure_projection.cpp
  core/gain_rules.cpp
  core/line.cpp
  core/line_fields.cpp
  core/line_rules.cpp
  core/line_reference.cpp
  core/lyapunov_monitor.cpp
  core/mode_label.cpp
  core/mode_regions.cpp
  core/plugin_law.cpp
  core/reference_profile.cpp
  core/run_metrics.cpp
  core/scenario_validation.cpp
  core/spec_fields.cpp
  core/trace_shape.cpp
  core/simulation.cpp
)
target_include_directories(hstsim_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hstsim_engine PUBLIC Eigen3::Eigen PRIVATE Boost::headers hstsim_warnings)
# The engine's loops stay scalar: the right-hand side reads the state one double at a time, and
# a double loaded from half of a 16-byte vector store (what the auto-vectorised RK4 loops write)
# misses store-to-load forwarding on common x86 cores: -7 % steps/s on paper-case2.
target_compile_options(hstsim_engine PRIVATE -fno-tree-vectorize)
# Eigen's default assertions cost a factor in the inner loop; keep them in Debug only.
target_compile_definitions(hstsim_engine PUBLIC $<$<NOT:$<CONFIG:Debug>>:EIGEN_NO_DEBUG>)

# engine/runtime: the live runner (a scheduler of worker threads, a clock, a command queue, the history) and the headless
# run of `hstsim run`. No Beast, no JSON, no files: the server and the codec adapt them.
add_library(hstsim_runtime STATIC
  runtime/event_log.cpp
  runtime/headless_run.cpp
  runtime/history_store.cpp
  runtime/session_info.cpp
  runtime/session_recorder.cpp
  runtime/session_stepper.cpp
  runtime/sim_runner.cpp
  runtime/sim_scheduler.cpp
  runtime/thread_name.cpp
  runtime/wall_clock.cpp
)
target_link_libraries(hstsim_runtime PUBLIC hstsim_engine Threads::Threads PRIVATE hstsim_warnings)

# engine/plugin: the dlopen loader of user control laws (hstsim_controller.h is their C ABI).
add_library(hstsim_plugin STATIC plugin/plugin_library.cpp)
target_link_libraries(hstsim_plugin PUBLIC hstsim_engine PRIVATE ${CMAKE_DL_LIBS} hstsim_warnings)
