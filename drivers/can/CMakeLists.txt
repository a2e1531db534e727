# CAN drivers (DESIGN 5): socketcan/ (Linux raw sockets) and dronecan/ (pure codec and the IMU
# source built on hal::CanBus).
saflip_add_subdirectories()
