# libFuzzer targets for every LiDAR decoder, the capture reader and the MAVLink parser (DESIGN 10). Built only with
# SAFLIP_FUZZ (the `ci` preset: clang with ASan + UBSan on every library already); the fuzzer
# runtime is linked into these executables only. Each ctest entry (label `fuzz`) fuzzes for 30 s
# starting from the committed corpus in corpus/<target>/ (read-only: new inputs go to the build
# tree). Reproduce a crash: ./fuzz_<target> crash-<hash>.
if(NOT SAFLIP_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SAFLIP_FUZZ needs clang (libFuzzer)")
endif()

# The code under test is compiled INTO each fuzzer (not linked from its library) so that it gets
# libFuzzer's coverage instrumentation; the libraries themselves stay free of fuzzer flags.
function(saflip_add_fuzzer name corpus)
  set(sources ${name}.cpp)
  set(deps)
  foreach(lib ${ARGN})
    get_target_property(lib_sources ${lib} SOURCES)
    get_target_property(lib_dir ${lib} SOURCE_DIR)
    foreach(src ${lib_sources})
      list(APPEND sources ${lib_dir}/${src})
    endforeach()
    get_target_property(lib_includes ${lib} INCLUDE_DIRECTORIES)
    get_target_property(lib_deps ${lib} LINK_LIBRARIES)
    list(APPEND includes ${lib_includes})
    if(lib_deps)
      list(APPEND deps ${lib_deps})
    endif()
  endforeach()
  add_executable(${name} ${sources})
  target_include_directories(${name} PRIVATE ${includes})
  target_link_libraries(${name} PRIVATE ${deps})
  saflip_target_defaults(${name})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${corpus})
  file(MAKE_DIRECTORY ${work})
  set(seeds)  # the committed corpus, when there is one
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
    set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  endif()
  add_test(NAME ${name}
           COMMAND ${name} -max_total_time=30 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
                   ${work} ${seeds})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()

saflip_add_fuzzer(fuzz_velodyne velodyne saflip_drivers_velodyne)
saflip_add_fuzzer(fuzz_ouster ouster saflip_drivers_ouster)
saflip_add_fuzzer(fuzz_pcap pcap saflip_drivers_pcap)

# MAVLink: the seed corpus is written into the build tree at test time from the golden frames in
# ../shared/data/mavlink (fixture fuzz_mavlink.seed) into its work directory; corpus/mavlink holds
# only inputs CI's fuzzing once found (zero_length_heartbeat: a frame with an empty payload, which
# the harness's re-encoding oracle got wrong), so every run replays them.
find_package(nlohmann_json 3 REQUIRED)
saflip_add_fuzzer(fuzz_mavlink mavlink saflip_drivers_mavlink)
add_executable(fuzz_mavlink_seed fuzz_mavlink_seed.cpp)
target_link_libraries(fuzz_mavlink_seed PRIVATE saflip_drivers_mavlink nlohmann_json::nlohmann_json)
saflip_target_defaults(fuzz_mavlink_seed)
set(mavlink_seed ${CMAKE_CURRENT_BINARY_DIR}/corpus_mavlink)
add_test(NAME fuzz_mavlink.seed COMMAND fuzz_mavlink_seed ${SAFLIP_SHARED_DATA}/mavlink/golden.json ${mavlink_seed})
set_tests_properties(fuzz_mavlink.seed PROPERTIES LABELS fuzz FIXTURES_SETUP mavlink_seed TIMEOUT 60)
set_tests_properties(fuzz_mavlink PROPERTIES FIXTURES_REQUIRED mavlink_seed)
