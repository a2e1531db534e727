# Runs one small case of every benchmark family with JSON output and checks the result parses and
# names the cases as the issues require.
execute_process(
  COMMAND ${BENCH} --benchmark_filter=/28800/ --benchmark_min_time=0.001 --benchmark_format=json
  OUTPUT_FILE ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "saflip_bench exited with ${rc}")
endif()
execute_process(
  COMMAND ${PYTHON} -c "import json,sys; d=json.load(open(sys.argv[1])); names=[b['name'] for b in d['benchmarks']]; need=['BM_Index/saflip/28800/10','BM_Index/nanoflann10/28800/10','BM_Index/nanoflann20/28800/40','BM_Index/brute/28800/40']; missing=[n for n in need if n not in names]; sys.exit('missing: %s' % missing if missing else 0)" ${OUT}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "benchmark JSON check failed")
endif()
