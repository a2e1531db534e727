# saflip_rt_executive: the fixed-rate executive (DESIGN 6) over hal::Clock - absolute deadlines,
# overruns counted and skipped, wake-up latency and cycle-time histograms, a signal-safe stop - the
# real-time set-up a main calls before the loop (mlockall, stack prefault, SCHED_FIFO, affinity),
# and the non-real-time drainer thread. The firmware and `saflip sim run` run this same loop.
find_package(Threads REQUIRED)
saflip_add_library(NAME saflip_rt_executive REALTIME
  SOURCES
    src/latency_histogram.cpp
    src/executive.cpp
    src/rt_setup.cpp
    src/drainer.cpp
  DEPENDS saflip_hal Threads::Threads)
