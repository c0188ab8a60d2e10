# `spf`: one executable, one source file per subcommand group (each registers itself).
file(GLOB SPF_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/spf/*.cpp)
add_executable(spf_cli ${SPF_CLI_SOURCES})
set_target_properties(spf_cli PROPERTIES OUTPUT_NAME spf)
target_link_libraries(spf_cli PRIVATE spf CLI11::CLI11)
# The bag converter and its Python environment live in the source tree (scripts/setup.sh).
target_compile_definitions(spf_cli PRIVATE SPF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
