# saflip_rt_app: the flight application the executive runs each period (DESIGN 6): autopilot
# gating (the mission advances only while the autopilot is armed and in OFFBOARD / GUIDED),
# heartbeat-loss failsafe, FlightCycle, camera triggers with capture records, rate-limited operator
# text and the link's own duties. Over hal interfaces only; the firmware and the simulator wire it.
saflip_add_library(NAME saflip_rt_app REALTIME
  SOURCES
    src/flight_app.cpp
    src/operator_texts.cpp
  DEPENDS saflip_rt_cycle saflip_rt_executive saflip_hal saflip_rt_telemetry)
