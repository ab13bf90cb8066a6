# Fuzz targets. With SKYPLAN_FUZZ (clang, scripts/fuzz.sh) each is a libFuzzer binary; otherwise
# each links a replay driver (replay_main.cpp) and a ctest case replays its seed corpus and every
# input in regressions/<target>/ (the crashing inputs found so far, each fixed).
set(_skyplan_fuzz_targets config octomap movingai cityjson geojson planner)
# Seeds from data/ replayed as well (scripts/fuzz.sh seeds its corpora with the same files).
set(_d ${PROJECT_SOURCE_DIR}/data)
set(_seeds_config ${_d}/city25.cfg ${_d}/city1k.cfg ${_d}/delft.cfg)
set(_seeds_octomap ${_d}/geb079.bt ${_d}/mbzirc_challenge3.bt)
set(_seeds_movingai ${_d}/Simple.3dmap)
set(_seeds_cityjson ${_d}/rotterdam_subset.json ${PROJECT_SOURCE_DIR}/test/city/data/small.city.json)
set(_seeds_geojson ${PROJECT_SOURCE_DIR}/test/city/data/footprints.geojson)
set(_seeds_planner "")
foreach(t ${_skyplan_fuzz_targets})
  if(SKYPLAN_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} fuzz_${t}.cpp replay_main.cpp)
    add_test(NAME fuzz.replay_${t}
             COMMAND fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t} ${_seeds_${t}})
  endif()
  target_link_libraries(fuzz_${t} PRIVATE skyplan::skyplan nlohmann_json::nlohmann_json
                        skyplan_build_flags)
endforeach()
