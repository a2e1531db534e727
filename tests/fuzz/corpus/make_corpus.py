#!/usr/bin/env python3
"""Writes the seed corpus of the LiDAR fuzz targets from the byte layouts in
../shared/notes/lidar-formats.md (synthetic: no shared capture is copied into the repository).
Run from this folder: python3 make_corpus.py. Deterministic."""
import random
import struct

random.seed(1)


def velodyne_packet(az0, ts_us, mode=0x37, product=0x22, step=40, dual=False):
    out = b""
    for b in range(12):
        az = (az0 + (b // 2 if dual else b) * step) % 36000
        out += struct.pack("<HH", 0xEEFF, az)
        for _ in range(32):
            d = 0 if random.random() < 0.1 else random.randint(250, 60000)
            out += struct.pack("<HB", d, random.randint(0, 255))
    return out + struct.pack("<IBB", ts_us, mode, product)


def position_packet(ts_us, pps, nmea):
    p = bytearray(512)
    p[0xC6:0xCA] = struct.pack("<I", ts_us)
    p[0xCA] = pps
    p[0xCE:0xCE + len(nmea)] = nmea
    return bytes(p)


def framed(option, packets):
    return bytes([option]) + b"".join(struct.pack("<H", len(p)) + p for p in packets)


def ouster_legacy(frame, first_col, n=16, w=512):
    out = b""
    for c in range(16):
        m = first_col + c
        out += struct.pack("<QHHI", 10**9 + m * 195312, m, frame, m * 90112 // w)
        for _ in range(n):
            out += struct.pack("<IHHHH", random.randint(0, 200000), 7, 100, 50, 0)
        out += struct.pack("<I", 0xFFFFFFFF)
    return out


def ouster_rng19(frame, first_col, n=16, serial=992210000957, init_id=5431293):
    out = struct.pack("<HH", 1, frame) + init_id.to_bytes(3, "little") + serial.to_bytes(5, "little") + bytes(20)
    for c in range(16):
        out += struct.pack("<QHH", 10**9 + (first_col + c) * 195312, first_col + c, 1)
        for _ in range(n):
            out += struct.pack("<IHHHH", random.randint(0, 0x7FFFF), 9, 100, 50, 0)
    return out + bytes(32)


def imu():
    return struct.pack("<QQQ6f", 1, 2, 3, 0.01, -0.02, 1.0, 0.5, -0.5, 0.1)


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)


write("velodyne/strongest_3", framed(0x00, [velodyne_packet(1000 + 480 * k, 1000000 + 1327 * k) for k in range(3)]))
write("velodyne/wrap", framed(0x00, [velodyne_packet((35500 + 480 * k) % 36000, 5000 + 1327 * k) for k in range(3)]))
write("velodyne/dual_last", framed(0x80, [velodyne_packet(200 + 240 * k, 9000 + 664 * k, 0x39, dual=True) for k in range(3)]))
write("velodyne/hires_gap", framed(0x02, [velodyne_packet(0, 100, 0x38, 0x24), velodyne_packet(2000, 100 + 1327 * 4, 0x38, 0x24)]))
write("velodyne/old_firmware_0x21", framed(0x00, [velodyne_packet(7000, 3000, 0x37, 0x21)]))
write("velodyne/position", framed(0x00, [position_packet(123456, 2, b"$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A")]))
write("velodyne/vli16_size", framed(0x00, [velodyne_packet(0, 0) + bytes(6)]))

write("ouster/legacy_frame_end", framed(0x00, [ouster_legacy(5, 480), ouster_legacy(5, 496), ouster_legacy(6, 0)]))
write("ouster/legacy_first", framed(0x00, [ouster_legacy(1, 0), ouster_legacy(1, 16)]))
write("ouster/rng19", framed(0x01, [ouster_rng19(9, 0), ouster_rng19(9, 16), ouster_rng19(10, 0)]))
write("ouster/imu", framed(0x00, [imu()]))


def ip_frame(payload_ip, ident=1, frag=0, more=False, proto=17, vlan=False):
    eth = b"\xff" * 6 + b"\x60\x76\x88\x00\x00\x00" + (b"\x81\x00\x00\x05" if vlan else b"") + b"\x08\x00"
    h = struct.pack(">BBHHHBBH4s4s", 0x45, 0, 20 + len(payload_ip), ident, (0x2000 if more else 0) | frag, 64, proto, 0,
                    bytes([192, 168, 1, 201]), bytes([192, 168, 1, 100]))
    s = sum(struct.unpack(">10H", h))
    while s >> 16:
        s = (s & 0xFFFF) + (s >> 16)
    h = h[:10] + struct.pack(">H", ~s & 0xFFFF) + h[12:]
    return eth + h + payload_ip


def udp(sport, dport, payload):
    return struct.pack(">HHHH", sport, dport, 8 + len(payload), 0) + payload


def pcap(frames):
    out = struct.pack("<IHHiIII", 0xA1B2C3D4, 2, 4, 0, 0, 65535, 1)
    for k, f in enumerate(frames):
        out += struct.pack("<IIII", 1000 + k, 500, len(f), len(f)) + f
    return out


big = udp(7502, 7502, ouster_legacy(3, 0))
write("pcap/velodyne_and_position", pcap([ip_frame(udp(2368, 2368, velodyne_packet(100, 200))),
                                          ip_frame(udp(8308, 8308, position_packet(300, 0, b""))),
                                          ip_frame(udp(2368, 2368, velodyne_packet(580, 1527)), vlan=True)]))
write("pcap/fragments", pcap([ip_frame(big[1480:2960], 77, 185, True), ip_frame(big[:1480], 77, 0, True),
                              ip_frame(big[2960:], 77, 370, False), ip_frame(b"\x00" * 20, 3, 0, False, 6)]))
