# libFuzzer targets for every LiDAR decoder and the capture reader (DESIGN 10). Built only with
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
  add_test(NAME ${name}
           COMMAND ${name} -max_total_time=30 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
                   ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()

saflip_add_fuzzer(fuzz_velodyne velodyne saflip_drivers_velodyne)
saflip_add_fuzzer(fuzz_ouster ouster saflip_drivers_ouster)
saflip_add_fuzzer(fuzz_pcap pcap saflip_drivers_pcap)
