#!/usr/bin/env python3
"""Helpers of HIL scenario 2 (interoperation with can-utils), against golden.json from pydronecan.

  golden_interop.py cansend-args GOLDEN          -> `ID#DATA` per line: the single-frame cases
  golden_interop.py canplayer-log GOLDEN IFACE   -> candump -L log of the multi-frame cases
  golden_interop.py send-jsonl GOLDEN            -> the cases as `saflip can send` JSON lines
  golden_interop.py check-dump GOLDEN DUMP       -> dump's JSON lines equal the decoded fields
  golden_interop.py check-candump GOLDEN LOG     -> candump -L lines equal the golden frames
  golden_interop.py bad-frames GOLDEN            -> malformed frames, one per drop reason below
  golden_interop.py check-summary DUMP_STDERR    -> dump counted exactly those, by reason
Exits 0 when the check holds, 1 with a message naming the case when it does not.
"""
import json
import struct
import sys


def f32(x):
    """x rounded to float32, as saflip prints its fields."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def same(want, got, path):
    if isinstance(want, dict):
        if not isinstance(got, dict) or set(want) != set(got):
            return f"{path}: keys {sorted(got) if isinstance(got, dict) else got} != {sorted(want)}"
        for k in want:
            err = same(want[k], got[k], f"{path}.{k}")
            if err:
                return err
        return None
    if isinstance(want, list):
        if not isinstance(got, list) or len(want) != len(got):
            return f"{path}: {got} != {want}"
        for i, (w, g) in enumerate(zip(want, got)):
            err = same(w, g, f"{path}[{i}]")
            if err:
                return err
        return None
    if isinstance(want, float) or isinstance(got, float):
        # Exact, and -0.0 must stay -0.0.
        if f32(want) != f32(got) or str(f32(want))[0] != str(f32(got))[0]:
            return f"{path}: {got!r} != {want!r}"
        return None
    return None if want == got else f"{path}: {got!r} != {want!r}"


def main():
    cmd, golden = sys.argv[1], json.load(open(sys.argv[2]))
    cases = golden["cases"]
    # One cansend process per frame costs ~0.1 s in a loaded UML guest, so an 18-frame transfer
    # would outlast DroneCAN's 2 s transfer timeout: multi-frame cases go through canplayer.
    # The single-frame cases come first in the file, so the order of all cases is kept.
    if cmd == "cansend-args":
        for c in cases:
            if len(c["frames"]) == 1:
                f = c["frames"][0]
                print(f"{f['id_hex'].upper()}#{f['data_hex'].upper()}")
        return 0
    if cmd == "canplayer-log":
        if any(len(c["frames"]) == 1 for c in cases[cases.index(next(c for c in cases if len(c["frames"]) > 1)):]):
            print("golden_interop.py: single-frame cases must come first")
            return 2
        for c in cases:
            if len(c["frames"]) > 1:
                for f in c["frames"]:
                    print(f"(0.000000) {sys.argv[3]} {f['id_hex'].upper()}#{f['data_hex'].upper()}")
        return 0
    if cmd == "bad-frames":
        imu = next(c for c in cases if c["name"] == "raw_imu_no_covariance")
        frames = [(f["id_hex"].upper(), f["data_hex"].upper()) for f in imu["frames"]]
        # bad_crc: a whole transfer with one payload byte flipped.
        for i, (ident, data) in enumerate(frames):
            if i == 3:
                data = "%02X" % (int(data[:2], 16) ^ 0x01) + data[2:]
            print(f"{ident}#{data}")
        # wrong_toggle: a start frame with the toggle bit set.
        ident, data = frames[0]
        print(f"{ident}#{data[:-2]}{int(data[-2:], 16) | 0x20:02X}")
        # unknown_type: a single-frame message of data type 1234 from node 5.
        print(f"{(16 << 24) | (1234 << 8) | 5:08X}#00C0")
        # wrong_dlc: an empty frame of a known type.
        print("1001552A#")
        # missing_start: the end frame of a NodeStatus transfer nobody started.
        print("1001552A#0102030405060747")
        return 0
    if cmd == "check-summary":
        summary = None
        for line in open(sys.argv[3]):
            if line.startswith("{"):
                summary = json.loads(line).get("summary")
        want = {"bad_crc": 1, "wrong_toggle": 1, "unknown_type": 1, "wrong_dlc": 1, "missing_start": 1}
        if summary is None:
            print("check-summary: no JSON summary from saflip can dump")
            return 1
        dropped = summary["dropped"]
        wrong = {k: v for k, v in dropped.items() if v != want.get(k, 0)}
        if wrong:
            print(f"check-summary: drop counts {dropped}, expected {want} and zero elsewhere")
            return 1
        print(f"check-summary: every malformed frame counted by its reason: {want}")
        return 0
    if cmd == "send-jsonl":
        for c in cases:
            print(json.dumps({k: c[k] for k in ("type", "source_node_id", "priority", "transfer_id", "fields")}))
        return 0
    if cmd == "check-dump":
        lines = [json.loads(l) for l in open(sys.argv[3]) if l.strip()]
        if len(lines) != len(cases):
            print(f"check-dump: {len(lines)} transfers decoded, expected {len(cases)}")
            return 1
        for c, got in zip(cases, lines):
            for key in ("type", "source_node_id", "transfer_id", "priority"):
                if got.get(key) != c[key]:
                    print(f"check-dump: {c['name']}: {key} {got.get(key)!r} != {c[key]!r}")
                    return 1
            if not isinstance(got.get("t_ns"), int) or got["t_ns"] <= 0:
                print(f"check-dump: {c['name']}: t_ns missing")
                return 1
            err = same(c["decoded"], got["fields"], c["name"])
            if err:
                print(f"check-dump: {err}")
                return 1
        print(f"check-dump: {len(cases)} transfers equal pydronecan's decoded fields")
        return 0
    if cmd == "check-candump":
        want = [(f["id_hex"].upper(), f["data_hex"].upper()) for c in cases for f in c["frames"]]
        got = []
        for line in open(sys.argv[3]):
            parts = line.split()  # (timestamp) iface ID#DATA
            if len(parts) == 3 and "#" in parts[2]:
                ident, data = parts[2].split("#", 1)
                if ident.upper() not in ("7FF", "7FE"):  # the scenario's readiness markers
                    got.append((ident.upper(), data.upper()))
        if got != want:
            for i, (w, g) in enumerate(zip(want, got)):
                if w != g:
                    print(f"check-candump: frame {i}: {g[0]}#{g[1]} != golden {w[0]}#{w[1]}")
                    return 1
            print(f"check-candump: {len(got)} frames recorded, golden has {len(want)}")
            return 1
        print(f"check-candump: {len(got)} frames equal the golden frames")
        return 0
    print(f"golden_interop.py: unknown command {cmd}")
    return 2


if __name__ == "__main__":
    sys.exit(main())
