# Runs saflip_bench_executive for one second (SCHED_OTHER, memory not locked: it needs no privilege
# and runs under ASan) and checks
# that its JSON parses and carries both sides' figures. CI checks the format, never the timing.
execute_process(COMMAND ${BENCH} --duration-s 1 --priority 0 --no-mlock OUTPUT_FILE ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "saflip_bench_executive exited with ${rc}")
endif()
execute_process(
  COMMAND ${PYTHON} -c "import json,sys; d=json.load(open(sys.argv[1])); keys=['samples','p50_us','p99_us','max_us','overruns']; missing=[s+'.'+k for s in ('saflip','cyclictest') for k in keys if k not in d[s]]; sys.exit('missing: %s' % missing if missing else (0 if d['saflip']['samples']==50 else 'saflip samples %s, expected 50' % d['saflip']['samples']))" ${OUT}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "executive benchmark JSON check failed")
endif()
