# saflip_drivers_systemd: systemd's readiness and watchdog notifications (sd_notify(3)) over the
# NOTIFY_SOCKET datagram socket, without libsystemd (one less library on the vehicle, and a send
# path that neither allocates nor blocks). The firmware sends READY=1 once it is flying and
# WATCHDOG=1 while the executive's health says the loop runs (deploy/saflip-fw.service).
saflip_add_library(NAME saflip_drivers_systemd REALTIME
  SOURCES src/notifier.cpp)
