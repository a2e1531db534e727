# saflip_rt_telemetry: the lock-free hand-off from the real-time thread to non-real-time consumers
# (logging, MCAP). Header-only.
saflip_add_library(NAME saflip_rt_telemetry INTERFACE DEPENDS saflip_core)
