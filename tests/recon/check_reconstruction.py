#!/usr/bin/env python3
"""ctest label recon: checks `saflip sim reconstruct`'s figures, and cross-checks its cloud-to-mesh
distances with CloudCompare's command line (-C2M_DIST) on the same files.

  check_reconstruction.py bars DIR           every capture registers, C2M mean <= 0.256 m, coverage
  check_reconstruction.py weaker DIR GOOD    DIR (low overlap) registers a smaller fraction, or
                                             covers less, than GOOD
  check_reconstruction.py cloudcompare DIR   CloudCompare's C2M distances of posed.ply to
                                             truth/mesh.ply equal saflip's within 1 cm
"""
import json
import os
import subprocess
import sys


def load(d):
    with open(os.path.join(d, "reconstruction", "reconstruction.json")) as f:
        return json.load(f)


def bars(d):
    r = load(d)
    print(json.dumps({k: r[k] for k in ("images", "registered_blind", "posed_points", "c2m_mean_m",
                                        "c2m_median_m", "c2m_p95_m", "roi_coverage_0p5m")}, indent=1))
    ok = True
    if r["registered_blind"] != r["images"]:
        print(f"FAIL: {r['registered_blind']} of {r['images']} captures registered blind")
        ok = False
    if not r["c2m_mean_m"] <= 0.256:
        print(f"FAIL: cloud-to-mesh mean {r['c2m_mean_m']:.3f} m > 0.256 m (the paper's figure)")
        ok = False
    if r["posed_points"] < 500:
        print(f"FAIL: only {r['posed_points']} posed points")
        ok = False
    if not r["roi_coverage_0p5m"] >= 0.5:
        print(f"FAIL: region of interest covered {r['roi_coverage_0p5m']:.3f} within 0.5 m")
        ok = False
    return ok


def weaker(d, good):
    r, g = load(d), load(good)
    fr = r["registered_blind"] / r["images"]
    fg = g["registered_blind"] / g["images"]
    print(f"low overlap: {r['registered_blind']}/{r['images']} registered, coverage {r['roi_coverage_0p5m']:.3f}; "
          f"overlapping: {g['registered_blind']}/{g['images']}, coverage {g['roi_coverage_0p5m']:.3f}")
    if fr < fg or r["roi_coverage_0p5m"] < g["roi_coverage_0p5m"] - 0.05:
        return True
    print("FAIL: the low-overlap mission reconstructs as well as the overlapping one")
    return False


def read_ply_scalar(path):
    """x, y, z, c2m_m of saflip's binary little-endian posed.ply."""
    import struct
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode()
    n = int([l for l in header.splitlines() if l.startswith("element vertex")][0].split()[2])
    props = [l.split()[2] for l in header.splitlines() if l.startswith("property float")]
    rec = struct.Struct("<" + "f" * len(props))
    out = []
    for i in range(n):
        v = rec.unpack_from(data, end + i * rec.size)
        out.append(dict(zip(props, v)))
    return out


def cloudcompare(d):
    rec = os.path.join(d, "reconstruction")
    ours = read_ply_scalar(os.path.join(rec, "posed.ply"))
    # A copy without saflip's scalar, so CloudCompare's own distance is the only one it writes.
    xyz = os.path.join(rec, "posed_xyz.asc")
    with open(xyz, "w") as f:
        for p in ours:
            f.write(f"{p['x']:.6f} {p['y']:.6f} {p['z']:.6f}\n")
    out = os.path.join(rec, "posed_c2m_cloudcompare.asc")
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    cmd = ["CloudCompare", "-SILENT", "-AUTO_SAVE", "OFF", "-C_EXPORT_FMT", "ASC", "-O", xyz, "-O",
           os.path.join(d, "truth", "mesh.ply"), "-C2M_DIST", "-SAVE_CLOUDS", "FILE", out]
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL, timeout=600)
    theirs = []
    with open(out) as f:
        for line in f:
            v = line.split()
            if len(v) >= 4:
                theirs.append(abs(float(v[3])))
    if len(theirs) != len(ours):
        print(f"FAIL: CloudCompare wrote {len(theirs)} points, saflip {len(ours)}")
        return False
    worst = max(abs(a["c2m_m"] - b) for a, b in zip(ours, theirs))
    mean_ours = sum(a["c2m_m"] for a in ours) / len(ours)
    mean_cc = sum(theirs) / len(theirs)
    print(f"C2M mean: saflip {mean_ours:.4f} m, CloudCompare {mean_cc:.4f} m; largest per-point difference {worst:.4f} m")
    if worst > 0.01:
        print("FAIL: saflip's cloud-to-mesh distances differ from CloudCompare's by more than 1 cm")
        return False
    return True


def main():
    what = sys.argv[1]
    ok = {"bars": lambda: bars(sys.argv[2]), "weaker": lambda: weaker(sys.argv[2], sys.argv[3]),
          "cloudcompare": lambda: cloudcompare(sys.argv[2])}[what]()
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
