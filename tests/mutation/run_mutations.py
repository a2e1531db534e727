#!/usr/bin/env python3
"""The mutation check (DESIGN 10): plausible slips, applied one at a time to a scratch copy of the
tree, must each make a test fail.

The list (mutations.list, a Python literal read with ast.literal_eval, never executed) holds one
dict per mutation:
  name         short id, unique
  file         path from the repository root
  original     exact text; it must occur exactly once in the file, else the check fails naming
               the mutation (a refactor moved or changed the code: update the entry)
  replacement  what the slip writes instead
  tests        test binaries that cover it, each "target" or "target:gtest_filter"
  equivalent   optional: why no test can tell this change apart (it is then not required to die,
               and runs only with --all, to confirm that it still survives)
  extra        optional, True: a near repeat of another entry, run only with --all (keeps the
               ctest entry within its CI budget)

The script copies the tree to a scratch folder (only files that changed since the last run, so a
rerun rebuilds little), configures it once without sanitizers, builds the listed test targets
once, checks they pass unmutated, then for each mutation: applies it, rebuilds (ninja recompiles
the touched file and relinks), runs the covering tests until one fails, reverts. It prints a table
and exits 1 when a mutation that is not marked equivalent survives, when a listed text is not
found exactly once, when a mutation does not compile, or when the unmutated tests fail.

Usage: run_mutations.py --source ROOT --work DIR [--compiler CXX] [--shared-data DIR]
                        [--only NAME[,NAME...] | --all] [--list FILE] [--check-only]
"""

import argparse
import ast
import filecmp
import os
import resource
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SKIP_DIRS = {".git", "build", "out", ".cache", "__pycache__"}
TEST_TIMEOUT_S = 300
KEYS = {"name", "file", "original", "replacement", "tests", "equivalent", "extra"}


def cpu_s():
    """CPU seconds (user + system) of every child waited for so far: on a shared machine the
    honest measure of what the check costs, beside the wall-clock time."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def fail(msg):
    print(f"mutation: {msg}", file=sys.stderr, flush=True)
    sys.exit(1)


def load_list(path):
    try:
        with open(path, encoding="utf-8") as f:
            entries = ast.literal_eval(f.read())
    except (OSError, ValueError, SyntaxError) as e:
        fail(f"{path}: cannot read the list: {e}")
    if not isinstance(entries, list):
        fail(f"{path}: expected a list of dicts")
    names = set()
    for i, m in enumerate(entries):
        where = f"{path}: entry {i + 1}"
        if not isinstance(m, dict):
            fail(f"{where}: expected a dict")
        unknown = set(m) - KEYS
        if unknown:
            fail(f"{where}: unknown keys {sorted(unknown)}")
        for key in ("name", "file", "original"):
            if not isinstance(m.get(key), str) or not m[key]:
                fail(f"{where}: '{key}' must be a non-empty string")
        if not isinstance(m.get("extra", False), bool):
            fail(f"{where} ({m['name']}): 'extra' must be True or False")
        if not isinstance(m.get("replacement"), str):
            fail(f"{where}: 'replacement' must be a string (empty deletes the original)")
        if not isinstance(m.get("tests"), list) or not m["tests"] or not all(isinstance(t, str) for t in m["tests"]):
            fail(f"{where} ({m['name']}): 'tests' must be a non-empty list of strings")
        if m["original"] == m["replacement"]:
            fail(f"{where} ({m['name']}): replacement equals the original")
        if m["name"] in names:
            fail(f"{where}: duplicate name {m['name']}")
        names.add(m["name"])
    return entries


def check_texts(entries, root):
    """Every original must occur exactly once: the loud failure that makes a merge safe."""
    bad = []
    for m in entries:
        path = os.path.join(root, m["file"])
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            bad.append(f"{m['name']}: {m['file']}: {e.strerror}")
            continue
        n = text.count(m["original"])
        if n != 1:
            what = "not found" if n == 0 else f"found {n} times"
            bad.append(f"{m['name']}: text {what} in {m['file']}: {m['original']!r}")
    if bad:
        fail("the list no longer matches the code (update these entries):\n  " + "\n  ".join(bad))


def sync_tree(src, dst):
    """Mirrors src into dst, copying only files whose content differs (mtimes of the rest are kept,
    so ninja rebuilds only what changed since the last run)."""
    seen = set()
    for dirpath, dirnames, filenames in os.walk(src):
        dirnames[:] = [d for d in dirnames if d not in SKIP_DIRS]
        rel_dir = os.path.relpath(dirpath, src)
        os.makedirs(os.path.join(dst, rel_dir), exist_ok=True)
        seen.add(os.path.normpath(rel_dir))
        for name in filenames:
            if name == ".git":
                continue
            rel = os.path.normpath(os.path.join(rel_dir, name))
            seen.add(rel)
            s = os.path.join(src, rel)
            d = os.path.join(dst, rel)
            if not os.path.exists(d) or not filecmp.cmp(s, d, shallow=False):
                shutil.copy2(s, d)
                os.utime(d)  # newer than anything built from the old content
    for dirpath, dirnames, filenames in os.walk(dst, topdown=False):
        for name in filenames + dirnames:
            rel = os.path.normpath(os.path.relpath(os.path.join(dirpath, name), dst))
            if rel not in seen:
                p = os.path.join(dst, rel)
                if os.path.isdir(p) and not os.path.islink(p):
                    shutil.rmtree(p)
                else:
                    os.remove(p)


def run(cmd, log, timeout=None, env=None):
    with open(log, "w", encoding="utf-8") as out:
        try:
            return subprocess.run(cmd, stdout=out, stderr=subprocess.STDOUT, timeout=timeout, env=env).returncode
        except subprocess.TimeoutExpired:
            return -1


def tail(path, n=30):
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            return "".join(f.readlines()[-n:])
    except OSError:
        return ""


def split_test(spec):
    target, _, flt = spec.partition(":")
    return target, flt


def find_binary(build, target):
    for dirpath, _, filenames in os.walk(os.path.join(build, "tests")):
        if target in filenames:
            return os.path.join(dirpath, target)
    fail(f"test binary {target} not found under {build}/tests")
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--source", required=True, help="repository root")
    ap.add_argument("--work", required=True, help="scratch folder (kept between runs)")
    ap.add_argument("--list", default=os.path.join(HERE, "mutations.list"))
    ap.add_argument("--compiler", default="", help="C++ compiler (default: CMake's choice)")
    ap.add_argument("--shared-data", default="", help="SAFLIP_SHARED_DATA for the scratch build")
    ap.add_argument("--only", default="", help="comma-separated names: run only these")
    ap.add_argument("--all", action="store_true", help="also run the extra and the equivalent entries")
    ap.add_argument("--check-only", action="store_true", help="only check that every text is found once")
    args = ap.parse_args()

    source = os.path.abspath(args.source)
    entries = load_list(args.list)
    check_texts(entries, source)
    if args.check_only:
        print(f"mutation: {len(entries)} entries, every text found exactly once")
        return 0
    if args.only:
        wanted = set(args.only.split(","))
        missing = wanted - {m["name"] for m in entries}
        if missing:
            fail(f"--only: no such mutations: {sorted(missing)}")
        entries = [m for m in entries if m["name"] in wanted]
    elif not args.all:
        skipped = [m for m in entries if m.get("extra") or "equivalent" in m]
        entries = [m for m in entries if not (m.get("extra") or "equivalent" in m)]
        print(f"mutation: {len(entries)} entries; {len(skipped)} extra or equivalent ones run with --all", flush=True)

    work = os.path.abspath(args.work)
    src = os.path.join(work, "src")
    build = os.path.join(work, "build")
    logs = os.path.join(work, "logs")
    os.makedirs(logs, exist_ok=True)
    jobs = str(max(1, min(2, os.cpu_count() or 1)))
    t_start = time.monotonic()

    sync_tree(source, src)
    # Release-ish (-O1: the tests run fast enough and it compiles faster than -O2), no sanitizers,
    # no fuzzers, no benchmarks; tests listed at ctest time, not after every relink.
    cfg = ["cmake", "-S", src, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
           "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG", "-DSAFLIP_BUILD_BENCH=OFF", "-DSAFLIP_SANITIZE=OFF",
           "-DSAFLIP_FUZZ=OFF", "-DSAFLIP_WERROR=OFF", "-DSAFLIP_CLANG_TIDY=OFF",
           "-DCMAKE_GTEST_DISCOVER_TESTS_DISCOVERY_MODE=PRE_TEST"]
    if args.compiler:
        cfg.append(f"-DCMAKE_CXX_COMPILER={args.compiler}")
    if args.shared_data:
        cfg.append(f"-DSAFLIP_SHARED_DATA={os.path.abspath(args.shared_data)}")
    if shutil.which("ccache") and not os.environ.get("CCACHE_DISABLE"):
        cfg.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
    if run(cfg, os.path.join(logs, "configure.log")) != 0:
        fail("configure failed:\n" + tail(os.path.join(logs, "configure.log")))
    t_configured = time.monotonic()

    targets = sorted({split_test(t)[0] for m in entries for t in m["tests"]})
    build_log = os.path.join(logs, "build.log")
    if run(["cmake", "--build", build, "--target", *targets, "-j", jobs], build_log) != 0:
        fail("the unmutated build failed:\n" + tail(build_log))
    t_built = time.monotonic()
    binaries = {t: find_binary(build, t) for t in targets}

    def run_test(spec, log):
        target, flt = split_test(spec)
        cmd = [binaries[target], "--gtest_brief=1"]
        if flt:
            cmd.append(f"--gtest_filter={flt}")
        return run(cmd, log, timeout=TEST_TIMEOUT_S, env={**os.environ, "ASAN_OPTIONS": "detect_leaks=0"})

    # The unmutated tests must pass, or no kill below would mean anything.
    specs = sorted({t for m in entries for t in m["tests"]})
    for spec in specs:
        log = os.path.join(logs, "baseline-" + spec.replace(":", "_").replace("*", "x").replace("/", "_") + ".log")
        if run_test(spec, log) != 0:
            fail(f"unmutated test fails: {spec}\n" + tail(log))
    t_baseline = time.monotonic()
    cpu_baseline = cpu_s()
    print(f"mutation: configure {t_configured - t_start:.0f} s, build {t_built - t_configured:.0f} s, "
          f"unmutated tests {t_baseline - t_built:.0f} s (wall); {cpu_baseline:.0f} CPU s so far", flush=True)

    # Mutations of one file run back to back: reverting one and applying the next then recompiles
    # that file once, not twice. (A reverted file is newer than the objects built from its mutant,
    # so the next build, in this run or the next, recompiles it.)
    order = {}
    for m in entries:
        order.setdefault(m["file"], len(order))
    rows = []
    for m in sorted(entries, key=lambda e: order[e["file"]]):
        path = os.path.join(src, m["file"])
        with open(path, encoding="utf-8") as f:
            original = f.read()
        if original.count(m["original"]) != 1:
            fail(f"{m['name']}: text not found exactly once in the scratch copy of {m['file']}")
        t0 = time.monotonic()
        c0 = cpu_s()
        killer = ""
        status = ""
        log_base = os.path.join(logs, m["name"])
        try:
            with open(path, "w", encoding="utf-8") as f:
                f.write(original.replace(m["original"], m["replacement"], 1))
            need = sorted({split_test(t)[0] for t in m["tests"]})
            if run(["cmake", "--build", build, "--target", *need, "-j", jobs], log_base + ".build.log") != 0:
                status = "DOES NOT COMPILE"
            else:
                for spec in m["tests"]:
                    rc = run_test(spec, log_base + ".test.log")
                    if rc != 0:
                        killer = spec if rc > 0 else f"{spec} (timeout or signal {rc})"
                        break
                if killer:
                    status = "killed" if "equivalent" not in m else "killed (listed as equivalent)"
                else:
                    status = "equivalent" if "equivalent" in m else "SURVIVED"
        finally:
            with open(path, "w", encoding="utf-8") as f:
                f.write(original)
        rows.append((m, status, killer, time.monotonic() - t0, cpu_s() - c0))
        print(f"mutation: {m['name']}: {status} {killer} ({rows[-1][3]:.0f} s, {rows[-1][4]:.0f} CPU s)", flush=True)

    w = max(len(m["name"]) for m in entries) if entries else 4
    print()
    print(f"{'mutation':<{w}}  {'result':<16}  {'wall s':>6}  {'CPU s':>6}  killed by / equivalent because")
    for m, status, killer, secs, cpu in rows:
        why = killer if killer else m.get("equivalent", "")
        print(f"{m['name']:<{w}}  {status:<16}  {secs:6.1f}  {cpu:6.1f}  {why}")
    bad = [r for r in rows if r[1] in ("SURVIVED", "DOES NOT COMPILE")]
    total = time.monotonic() - t_start
    killed = sum(1 for r in rows if r[1] == "killed")
    print(f"\nmutation: {killed} killed, {sum(1 for r in rows if r[1] == 'equivalent')} equivalent, "
          f"{len(bad)} failing, of {len(rows)}; {total:.0f} s in all, {cpu_s():.0f} CPU s "
          f"({cpu_baseline:.0f} of them to configure, build and run the unmutated tests)")
    for m, status, _, _, _ in rows:
        if status == "killed (listed as equivalent)":
            print(f"mutation: note: {m['name']} is listed as equivalent but a test kills it: drop the reason")
    if bad:
        for m, status, _, _, _ in bad:
            print(f"mutation: {m['name']} {status}: {m['file']}: {m['original']!r} -> {m['replacement']!r}",
                  file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
