# Benchmark programs: every <name>_bench.cpp here becomes the executable skyplan_<name>_bench.
# They print figures (and ratios against baselines run in the same process); they are not tests.
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${_benches})
  get_filename_component(name ${src} NAME_WE)
  add_executable(skyplan_${name} ${src})
  target_link_libraries(skyplan_${name} PRIVATE skyplan::skyplan nlohmann_json::nlohmann_json
                        skyplan_build_flags)
  target_compile_definitions(skyplan_${name} PRIVATE SKYPLAN_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endforeach()
