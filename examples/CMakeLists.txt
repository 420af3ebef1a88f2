find_package(nlohmann_json 3 REQUIRED)

# The command-line program `sbfdem`: one tool, one --help, a subcommand per capability.
add_executable(sbfdem_cli sbfdem/main.cpp)
set_target_properties(sbfdem_cli PROPERTIES OUTPUT_NAME sbfdem)
target_link_libraries(sbfdem_cli PRIVATE sbfdem::sbfdem nlohmann_json::nlohmann_json)
sbfdem_project_options(sbfdem_cli)
