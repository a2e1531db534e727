# drivers/linux: the firmware's clock and the Linux time helpers the drivers share.
saflip_add_test(NAME test_linux_time SOURCES test_linux_time.cpp LIBS saflip_drivers_linux)
