#!/bin/sh
# HIL runner (DESIGN 10): runs one scenario script with a working vcan interface, and exits with
# the scenario's exit code.
#
#   hil_run.sh [--mode auto|direct|uml] [--timeout S] [--work DIR] [--module KO]... -- SCENARIO [ARGS...]
#
# The scenario gets HIL_IFACE (a vcan interface that is up), HIL_WORK (a scratch directory on the
# host filesystem, kept after the run) and HIL_MODE; `lo` is up. It passes by exiting 0.
#
# direct: the host kernel has vcan (and we may create links): a fresh vcan is made on the host.
# uml:    the host kernel has no CAN. Debian's User-Mode Linux boots with the host's root as
#         hostfs, loads can, can-raw, can-dev, vcan (in that order), creates vcan0 and runs the
#         scenario as the guest's init. UML's own exit code does not carry the scenario's, so the
#         guest writes it to HIL_WORK/result, which this runner reads after the guest powers off.
# auto:   direct when possible, else uml.
# --module: an extra kernel module to load in the guest after the CAN modules, as a path under
#         the UML modules' kernel/ folder (e.g. net/sched/sch_plug.ko); direct mode uses modprobe.
#
# Exit codes: the scenario's; 124 timeout or no result; 125 the runner could not set up (bad
# usage, no vcan and no UML). Never 0 unless the scenario itself exited 0.
set -u

mode=auto
timeout_s=50
work=""
modules=""
while [ $# -gt 0 ]; do
  case "$1" in
    --mode) mode="$2"; shift 2 ;;
    --timeout) timeout_s="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --module) modules="$modules $2"; shift 2 ;;
    --) shift; break ;;
    *) echo "hil_run: unknown option $1 (expected --mode, --timeout, --work, then -- SCENARIO)" >&2; exit 125 ;;
  esac
done
if [ $# -lt 1 ]; then
  echo "hil_run: no scenario given (usage: hil_run.sh [options] -- SCENARIO [ARGS...])" >&2
  exit 125
fi
case "$mode" in auto|direct|uml) ;; *) echo "hil_run: --mode $mode: expected auto, direct or uml" >&2; exit 125 ;; esac
case "$timeout_s" in ''|*[!0-9]*) echo "hil_run: --timeout $timeout_s: expected whole seconds" >&2; exit 125 ;; esac
scenario=$(readlink -f "$1") || { echo "hil_run: scenario $1 not found" >&2; exit 125; }
shift
if [ ! -r "$scenario" ]; then
  echo "hil_run: scenario $scenario not readable" >&2
  exit 125
fi
if [ -z "$work" ]; then
  work=$(mktemp -d "${TMPDIR:-/tmp}/saflip-hil.XXXXXX") || exit 125
fi
mkdir -p "$work" || exit 125
work=$(readlink -f "$work")
rm -f "$work/result" "$work/scenario.log" "$work/uml.log"

# Quoted copy of the scenario's arguments for the generated guest init script.
quote() { printf "'%s'" "$(printf '%s' "$1" | sed "s/'/'\\\\''/g")"; }
args=""
for a in "$@"; do args="$args $(quote "$a")"; done

run_direct() {
  iface="shil$$"
  ip link add dev "$iface" type vcan 2>/dev/null || return 1
  ip link set "$iface" up || { ip link del "$iface"; return 1; }
  for m in $modules; do modprobe "$(basename "$m" .ko)" 2>/dev/null; done
  echo "hil_run: direct mode on $iface"
  HIL_IFACE="$iface" HIL_WORK="$work" HIL_MODE=direct timeout -k 5 "$timeout_s" sh "$scenario" "$@" \
    >"$work/scenario.log" 2>&1
  rc=$?
  ip link del "$iface" 2>/dev/null
  cat "$work/scenario.log"
  exit "$rc"
}

run_uml() {
  uml=$(command -v linux.uml || true)
  if [ -z "$uml" ]; then
    echo "hil_run: no vcan on this host and no User-Mode Linux (install the user-mode-linux package)" >&2
    exit 125
  fi
  init="$work/uml-init.sh"
  # The guest's init: PID 1 of a kernel whose root is the host's filesystem.
  cat >"$init" <<INIT
#!/bin/sh
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
export HOME=/root LANG=C.UTF-8 HIL_IFACE=vcan0 HIL_WORK=$(quote "$work") HIL_MODE=uml
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t tmpfs tmpfs /run
mods=/usr/lib/uml/modules/\$(uname -r)/kernel
setup_ok=1
# No kmod on these machines: load the modules, in order, with finit_module(2) from one python3.
python3 -c 'import ctypes, os, sys
libc = ctypes.CDLL(None, use_errno=True)
for path in sys.argv[1:]:
    fd = os.open(path, os.O_RDONLY)
    if libc.syscall(313, fd, b"", 0) != 0:
        print("hil_run(guest): loading", path, "failed:", os.strerror(ctypes.get_errno()))
        sys.exit(1)' \
  \$mods/net/can/can.ko \$mods/net/can/can-raw.ko \$mods/drivers/net/can/dev/can-dev.ko \
  \$mods/drivers/net/can/vcan.ko$(for m in $modules; do printf ' $mods/%s' "$m"; done) || setup_ok=0
ip link set lo up && ip link add dev vcan0 type vcan && ip link set vcan0 up || setup_ok=0
if [ \$setup_ok = 1 ]; then
  cd $(quote "$(pwd)")
  timeout -k 3 $((timeout_s - 5)) sh $(quote "$scenario")$args > $(quote "$work/scenario.log") 2>&1
  echo \$? > $(quote "$work/result.tmp")
else
  echo "guest setup failed" > $(quote "$work/scenario.log")
  echo 125 > $(quote "$work/result.tmp")
fi
mv $(quote "$work/result.tmp") $(quote "$work/result")
sync
echo o > /proc/sysrq-trigger
sleep 5
INIT
  chmod +x "$init"
  echo "hil_run: booting User-Mode Linux ($uml)"
  # UML keeps its RAM in a file under TMPDIR; mem is small so two guests fit beside the build.
  timeout -k 5 "$timeout_s" "$uml" mem=384M rootfstype=hostfs rootflags=/ rw quiet \
    init="$init" con0=fd:0,fd:1 con=null </dev/null >"$work/uml.log" 2>&1
  uml_rc=$?
  [ -f "$work/scenario.log" ] && cat "$work/scenario.log"
  if [ ! -f "$work/result" ]; then
    echo "hil_run: no result from the guest (UML exit $uml_rc); its console:" >&2
    tail -n 40 "$work/uml.log" >&2
    exit 124
  fi
  rc=$(cat "$work/result")
  case "$rc" in ''|*[!0-9]*) echo "hil_run: malformed result '$rc'" >&2; exit 124 ;; esac
  if [ "$rc" -ne 0 ]; then
    echo "hil_run: scenario exit $rc; guest console:" >&2
    tail -n 20 "$work/uml.log" >&2
  fi
  exit "$rc"
}

case "$mode" in
  direct) run_direct "$@"; echo "hil_run: --mode direct: cannot create a vcan interface on this host" >&2; exit 125 ;;
  uml) run_uml ;;
  auto) run_direct "$@"; run_uml ;;
esac
