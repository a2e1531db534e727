#!/bin/sh
# HIL scenario: saflip's SocketCAN driver against a real vcan (hil_socketcan_probe): frames, FD,
# timestamps, filters, kernel drops, error frames, ENOBUFS (needs the sch_plug module: the runner
# loads it with --module) and reopening. Usage: socketcan_driver.sh PROBE
exec "$1" "$HIL_IFACE"
