# The sd_notify client against real AF_UNIX datagram sockets the test binds (path and abstract).
saflip_add_test(NAME test_sd_notify SOURCES test_notifier.cpp LIBS saflip_drivers_systemd saflip_test_support)
# saflip-fw's watchdog feeding (rt_loop/fw/src/systemd_watchdog.hpp) on the real Executive.
saflip_add_test(NAME test_systemd_watchdog SOURCES test_systemd_watchdog.cpp
                LIBS saflip_rt_executive saflip_drivers_systemd)
target_include_directories(test_systemd_watchdog PRIVATE ${PROJECT_SOURCE_DIR}/rt_loop/fw/src)
