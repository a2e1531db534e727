# saflip_bench: Google Benchmark suite (DESIGN 9). Every case runs its baseline beside saflip in the
# same process, so ratios hold on a noisy machine. `--benchmark_format=json` for machine output.
find_package(benchmark REQUIRED)

saflip_add_executable(NAME saflip_bench
  SOURCES
    index_bench.cpp
  DEPENDS saflip_core saflip_test_support benchmark::benchmark)
set_target_properties(saflip_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# Further benchmark sources are added by their owners, one line each:
# target_sources(saflip_bench PRIVATE <file>.cpp)
# BM_Decode/<model>: LiDAR decode + scan assembly, packets per second.
target_sources(saflip_bench PRIVATE decode_bench.cpp)
target_link_libraries(saflip_bench PRIVATE saflip_drivers_velodyne saflip_drivers_ouster)

# The benchmark binary must run and its JSON must parse: CI checks the format, never the timing.
if(SAFLIP_BUILD_TESTS)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME bench_json_smoke
           COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:saflip_bench> -DPYTHON=${Python3_EXECUTABLE}
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke.json -P ${CMAKE_CURRENT_SOURCE_DIR}/json_smoke.cmake)
  set_tests_properties(bench_json_smoke PROPERTIES LABELS "unit;bench" TIMEOUT 300)
endif()
# BM_PlannerCycle/<points>/<N> and BM_PlannerCycleNanoflann/<points>/<N>: the whole planner cycle.
target_sources(saflip_bench PRIVATE planner_bench.cpp)
# BM_World*: simulator ground truth - batched vs single ray casts, nearest point, scoring queries.
target_sources(saflip_bench PRIVATE world_bench.cpp)
target_link_libraries(saflip_bench PRIVATE saflip_sim_scoring saflip_sim_world)
# saflip_bench_executive: the executive's wake-up latency beside cyclictest (rt-tests) in the same
# run, as JSON (issue 10). A long run is a measurement, not a test; CI only smokes a 1 s run.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
saflip_add_executable(NAME saflip_bench_executive SOURCES executive_latency.cpp
  DEPENDS saflip_rt_executive saflip_drivers_linux CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(saflip_bench_executive PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(SAFLIP_BUILD_TESTS)
  add_test(NAME bench_executive_json_smoke
           COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:saflip_bench_executive> -DPYTHON=${Python3_EXECUTABLE}
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/executive_smoke.json
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/executive_json_smoke.cmake)
  set_tests_properties(bench_executive_json_smoke PROPERTIES LABELS "unit;bench" TIMEOUT 60)
endif()
# BM_CalibSolve/{saflip,opencv}: the intrinsics solve beside OpenCV's calibrateCamera on the same corners.
find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d)
target_sources(saflip_bench PRIVATE calib_bench.cpp)
target_link_libraries(saflip_bench PRIVATE saflip_calib_intrinsics opencv_calib3d)
set_source_files_properties(calib_bench.cpp PROPERTIES COMPILE_DEFINITIONS SAFLIP_SHARED_DATA="${SAFLIP_SHARED_DATA}")
# BM_Deskew/<points> and BM_DeskewPerPoint/<points>: scan deskew beside a per-point baseline (issue 11).
target_sources(saflip_bench PRIVATE deskew_bench.cpp)
