# planbench: the benchmark tool. All logic is in the skyplan library (src/bench).
add_executable(planbench main.cpp)
target_link_libraries(planbench PRIVATE skyplan::skyplan skyplan_build_flags)
install(TARGETS planbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
