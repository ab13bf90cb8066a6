# Each subcommand is a cmd_<name>.cpp that registers itself (see Command.h).
file(GLOB _skyplan_cmds CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(skyplan_tool main.cpp ${_skyplan_cmds})
set_target_properties(skyplan_tool PROPERTIES OUTPUT_NAME skyplan)
target_link_libraries(skyplan_tool PRIVATE skyplan::skyplan nlohmann_json::nlohmann_json
                      Boost::program_options skyplan_build_flags)
install(TARGETS skyplan_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
