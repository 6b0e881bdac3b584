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
  codec/json_reader.cpp
  codec/preset_library.cpp
  codec/scenario_codec.cpp
  ${HSTSIM_PRESETS_CPP}
)
target_link_libraries(hstsim_codec PUBLIC hstsim_engine nlohmann_json::nlohmann_json PRIVATE hstsim_warnings)

# The one binary: hstsim run | serve | snapshot.
add_executable(hstsim
  cli/main.cpp
  cli/run_command.cpp
  cli/trace_writer.cpp
  cli/not_yet.cpp
  cli/snapshot_command.cpp
)
target_link_libraries(hstsim PRIVATE hstsim_codec CLI11::CLI11 hstsim_warnings)
