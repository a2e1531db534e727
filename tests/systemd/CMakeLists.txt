# The sd_notify client against real AF_UNIX datagram sockets the test binds (path and abstract).
saflip_add_test(NAME test_sd_notify SOURCES test_notifier.cpp LIBS saflip_drivers_systemd saflip_test_support)
