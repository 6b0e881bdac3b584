# server/codec: JSON <-> engine types (nlohmann-json); the presets embedded in the binary.

file(GLOB HSTSIM_PRESETS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/assets/scenarios/*.json)
set(HSTSIM_PRESETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/presets_data.cpp)
string(REPLACE ";" "|" HSTSIM_PRESETS_ARG "${HSTSIM_PRESETS}")
add_custom_command(
  OUTPUT ${HSTSIM_PRESETS_CPP}
  COMMAND ${CMAKE_COMMAND} "-DINPUTS=${HSTSIM_PRESETS_ARG}" -DOUTPUT=${HSTSIM_PRESETS_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_presets.cmake
  DEPENDS ${HSTSIM_PRESETS} ${PROJECT_SOURCE_DIR}/cmake/embed_presets.cmake
  COMMENT "Embedding scenario presets"
  VERBATIM)

add_library(hstsim_codec STATIC
  codec/api_codec.cpp
  codec/columns_frame.cpp
  codec/json_reader.cpp
  codec/preset_library.cpp
  codec/run_overrides.cpp
  codec/run_report.cpp
  codec/scenario_codec.cpp
  codec/scenario_request.cpp
  codec/comparison.cpp
  codec/plugin_catalog.cpp
  codec/controller_choice.cpp
  codec/foxglove_codec.cpp
  codec/subprotocols.cpp
  codec/trace_columns.cpp
  codec/trace_csv.cpp
  codec/csv_fields.cpp
  codec/line_codec.cpp
  codec/line_csv.cpp
  codec/mat_writer.cpp
  codec/text_file.cpp
  codec/trace_mat.cpp
  codec/trace_export.cpp
  ${HSTSIM_PRESETS_CPP}
)
target_link_libraries(hstsim_codec PUBLIC hstsim_runtime nlohmann_json::nlohmann_json PRIVATE hstsim_mat_matio hstsim_version hstsim_warnings)
# matio itself, behind codec/mat_file.hpp: linked by everything but the hstsim binary, which has
# it from the MAT module (server/module/). Position-independent, for the module.
add_library(hstsim_mat_matio STATIC codec/matio_file.cpp)
target_include_directories(hstsim_mat_matio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(hstsim_mat_matio PRIVATE PkgConfig::MATIO hstsim_warnings)
set_target_properties(hstsim_mat_matio PROPERTIES POSITION_INDEPENDENT_CODE ON)

# server/render: the OSMesa/EGL track-plot renderer (hstsim snapshot, /api/snapshot.png).
add_subdirectory(render)

# server/study: campaigns (hstsim batch, batch-merge, tune): hstsim_campaign, the runner
# (sampling, the worker pool, the results table, summaries; needs the codec: fields are varied by
# their path in the scenario's JSON form), and hstsim_study over it with the renderer (the
# plots) and the tune; no Beast.
add_subdirectory(study)

# server/http, Beast-free half: routing, validation, handlers, static files, guards, metrics.
# Tests and fuzzers of the API link only this.
# The OpenAPI document: the hand-written http/openapi.json completed by openapi_generator with
# what C++ holds the one copy of (the version, the gain table), then embedded.
add_executable(openapi_generator http/openapi_generator.cpp)
target_link_libraries(openapi_generator PRIVATE hstsim_engine hstsim_version nlohmann_json::nlohmann_json hstsim_warnings)
set(HSTSIM_OPENAPI_JSON ${CMAKE_CURRENT_BINARY_DIR}/openapi.json)
add_custom_command(
  OUTPUT ${HSTSIM_OPENAPI_JSON}
  COMMAND openapi_generator ${CMAKE_CURRENT_SOURCE_DIR}/http/openapi.json ${HSTSIM_OPENAPI_JSON}
  DEPENDS openapi_generator ${CMAKE_CURRENT_SOURCE_DIR}/http/openapi.json
  COMMENT "Generating the OpenAPI document"
  VERBATIM)
set(HSTSIM_OPENAPI_CPP ${CMAKE_CURRENT_BINARY_DIR}/openapi_data.cpp)
add_custom_command(
  OUTPUT ${HSTSIM_OPENAPI_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${HSTSIM_OPENAPI_JSON} -DOUTPUT=${HSTSIM_OPENAPI_CPP}
          -DNAMESPACE=hstsim::http -DFUNCTION=openapi_document -P ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  DEPENDS ${HSTSIM_OPENAPI_JSON} ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  COMMENT "Embedding the OpenAPI document"
  VERBATIM)
add_library(hstsim_api STATIC
  http/api.cpp
  http/api_context.cpp
  http/base_path.cpp
  http/export_pool.cpp
  http/fault_handlers.cpp
  http/gain_handlers.cpp
  http/history_handlers.cpp
  http/live_session.cpp
  http/meta_handlers.cpp
  http/route_table.cpp
  http/run_handlers.cpp
  http/state_cache.cpp
  http/scenario_handlers.cpp
  http/snapshot_handler.cpp
  http/http_types.cpp
  http/request_guard.cpp
  http/server_metrics.cpp
  http/session_handlers.cpp
  http/session_registry.cpp
  http/static_files.cpp
  http/stream_broadcaster.cpp
  http/tick_schedule.cpp
  http/trace_query.cpp
  http/dashboard_protocol.cpp
  http/foxglove_protocol.cpp
  ${HSTSIM_OPENAPI_CPP}
)
target_link_libraries(hstsim_api PUBLIC hstsim_codec prometheus-cpp::core PRIVATE hstsim_track_panels hstsim_version hstsim_warnings)

# server/snapshot: runs turned into track plots: the render thread of `hstsim serve` (over the
# runner's history), the headless recording of `hstsim snapshot`, atomic PNG files.
add_library(hstsim_snapshot STATIC
  snapshot/atomic_file.cpp
  snapshot/render_service.cpp
  snapshot/track_recording.cpp
)
target_link_libraries(hstsim_snapshot PUBLIC hstsim_api hstsim_render PRIVATE hstsim_warnings)

# server/http, Beast half: the listener, the sessions and the server. Asio and Beast are compiled
# once, in beast_impl.cpp.
# Everything that includes Asio or Beast links hstsim_beast: the same configuration macros on
# every such file (a mismatch changes class layouts) and the one compiled implementation.
add_library(hstsim_beast STATIC http/beast_impl.cpp)
target_compile_definitions(hstsim_beast PUBLIC BOOST_ASIO_SEPARATE_COMPILATION BOOST_BEAST_SEPARATE_COMPILATION
                                               BOOST_ASIO_NO_DEPRECATED)
target_link_libraries(hstsim_beast PUBLIC Boost::headers Threads::Threads)
add_library(hstsim_http STATIC
  http/http_server.cpp
  http/connection_deadline.cpp
  http/http_session.cpp
  http/listener.cpp
  http/websocket_session.cpp
)
target_link_libraries(hstsim_http PUBLIC hstsim_api hstsim_beast PRIVATE hstsim_version hstsim_warnings)

# server/module: the renderer and matio as MODULE libraries built beside the binary and opened on
# first use (module/module_loader.hpp says why, and where they are looked for). Each holds the
# static library and exports only its entry points (module/module_entries.hpp).
add_library(hstsim_module_loader STATIC module/module_loader.cpp)
target_include_directories(hstsim_module_loader PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hstsim_module_loader PUBLIC ${CMAKE_DL_LIBS} PRIVATE hstsim_warnings)
add_library(hstsim_render_module MODULE module/render_module.cpp)
target_link_libraries(hstsim_render_module PRIVATE hstsim_render hstsim_warnings)
add_library(hstsim_mat_module MODULE module/mat_module.cpp)
target_link_libraries(hstsim_mat_module PRIVATE hstsim_mat_matio hstsim_engine hstsim_warnings)
foreach(m render mat)
  set_target_properties(hstsim_${m}_module PROPERTIES OUTPUT_NAME hstsim_${m} LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                                                      CXX_VISIBILITY_PRESET hidden)
  # (No -z defs: in the fuzz preset's build the sanitizers' runtime is the binary's, not the module's.)
  target_link_options(hstsim_${m}_module PRIVATE -Wl,--exclude-libs,ALL)
endforeach()
# The binary's make_renderer, open_mat_file and mat_v73_available: the modules'. An OBJECT
# library, so that these definitions come before the archives' in the link and those (with OSMesa
# and matio) are not taken; --as-needed then drops the libraries nothing calls any more.
add_library(hstsim_from_modules OBJECT module/render_from_module.cpp module/mat_from_module.cpp)
target_link_libraries(hstsim_from_modules PUBLIC hstsim_module_loader PRIVATE hstsim_engine hstsim_warnings)

# The one binary: hstsim run | serve | snapshot | batch | batch-merge | tune.
add_executable(hstsim
  cli/batch_command.cpp
  cli/main.cpp
  cli/run_command.cpp
  cli/serve_command.cpp
  cli/snapshot_command.cpp
  cli/study_command.cpp
  cli/tune_command.cpp
)
target_link_libraries(hstsim PRIVATE hstsim_http hstsim_snapshot hstsim_plugin CLI11::CLI11 hstsim_version hstsim_warnings)
target_compile_definitions(hstsim PRIVATE HSTSIM_WEB_ROOT="${PROJECT_BINARY_DIR}/web" HSTSIM_LINES_DIR="${PROJECT_SOURCE_DIR}/assets/lines")
target_link_libraries(hstsim PRIVATE hstsim_study hstsim_from_modules)
target_link_options(hstsim PRIVATE -Wl,--as-needed)
add_dependencies(hstsim hstsim_render_module hstsim_mat_module)

# server/python: the hstsim Python module (run, compare, batch, Simulation, a Python callable as the
# law), built into build/<preset>/python.
if(HSTSIM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
