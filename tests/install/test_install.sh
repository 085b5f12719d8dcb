#!/usr/bin/env bash
# cmake --install into a scratch prefix: the files land in their FHS places, systemd-analyze
# verifies the unit, and the installed stliod started as the unit starts it (its ExecStart with
# the directories systemd would pass, the installed Cyclone XML) reaches READY on a test notify
# socket, estimates a recording the installed stlio-sim made and stlio-replay publishes, its
# odometry received by the installed stlio-record, and stops cleanly on SIGTERM with its state
# files written; cpack makes a Debian package of it that apt accepts.
# Usage: test_install.sh BUILD_DIR WORK_DIR DOMAIN
set -euo pipefail
build=$1 work=$2 domain=$3
rm -rf "$work"
mkdir -p "$work"
prefix="$work/usr"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"

etc="$prefix/etc/stlio"
for f in "$prefix/bin/stliod" "$prefix/bin/stlio-replay" "$prefix/bin/stlio-record" \
         "$prefix/bin/stlio-run" "$prefix/bin/stlio-eval" "$prefix/bin/stlio-sim" \
         "$prefix/bin/stlio-deadreckon" "$etc/drivers/ouster.yaml" "$prefix/share/doc/stlio/first-run.md" \
         "$etc/stliod.yaml" "$etc/cyclonedds.xml" "$etc/sensors/vlp16.yaml" \
         "$prefix/share/stlio/idl/stlio_msgs.idl" "$prefix/share/stlio/idl/ros2/sensor_msgs.idl" \
         "$prefix/share/doc/stlio/daemon/README.md" "$prefix/lib/systemd/system/stliod.service"; do
  [ -e "$f" ] || { echo "not installed: $f"; exit 1; }
done
unit="$prefix/lib/systemd/system/stliod.service"
grep -q "^ExecStart=$prefix/bin/stliod " "$unit" || { echo "ExecStart does not name $prefix/bin/stliod"; exit 1; }
systemd-analyze verify "$unit"

# The unit's command line as systemd runs it: ${CONFIGURATION_DIRECTORY}, ${STATE_DIRECTORY}.
state="$work/state"
exec_start=$(sed -n 's/^ExecStart=//p' "$unit")
exec_start=${exec_start//'${CONFIGURATION_DIRECTORY}'/$etc}
exec_start=${exec_start//'${STATE_DIRECTORY}'/$state}
environment=$(sed -n 's/^Environment=CYCLONEDDS_URI=//p' "$unit")
export CYCLONEDDS_URI=${environment//'${CONFIGURATION_DIRECTORY}'/$etc}
grep -q 'NetworkInterface name="lo"' "${CYCLONEDDS_URI#file://}"  # loopback as shipped

# A short recording of the built-in scene, made by the installed simulator.
"$prefix/bin/stlio-sim" "$work/sim" --duration 5 --no-benchmark --quiet > "$work/sim.log" 2>&1 ||
  { cat "$work/sim.log"; exit 1; }

python3 - "$work" "$prefix/bin" "$domain" $exec_start <<'PY'
import os, signal, socket, subprocess, sys, time
work, bin_dir, domain, argv = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
sock_path, log_path = work + "/notify.sock", work + "/stliod.log"
etc = os.path.dirname(os.environ["CYCLONEDDS_URI"][len("file://"):])
s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
s.bind(sock_path)
s.settimeout(0.2)
env = dict(os.environ, NOTIFY_SOCKET=sock_path, WATCHDOG_USEC="2000000")
p = subprocess.Popen(argv + ["--domain", domain], env=env, stdout=open(log_path, "w"),
                     stderr=subprocess.STDOUT)
got, end = "", time.time() + 15
while "READY=1" not in got and time.time() < end:
    try:
        got += s.recv(4096).decode() + "\n"
    except socket.timeout:
        if p.poll() is not None:
            break
if "READY=1" not in got:
    p.kill()
    sys.exit("no READY=1 from the installed stliod: " + open(log_path).read())
# Keep reading the notify socket as systemd does: stliod sends STATUS every 0.2 s, and a full
# socket queue would block it.
import threading
def drain():
    while True:
        try:
            s.recv(4096)
        except socket.timeout:
            pass
        except OSError:
            return
threading.Thread(target=drain, daemon=True).start()
# The recording through the installed replay (flow-controlled on the daemon's odometry), the
# daemon's outputs written by the installed recorder.
record = subprocess.Popen([bin_dir + "/stlio-record", "--out", work + "/rec", "--domain", domain,
                           "--config", etc + "/sensors/vlp16.yaml"],
                          stdout=open(work + "/record.log", "w"), stderr=subprocess.STDOUT)
time.sleep(1.0)  # subscribed before the first scan
replay = subprocess.run([bin_dir + "/stlio-replay", work + "/sim/data.bag", "--fast", "--domain",
                         domain, "-q"], capture_output=True, text=True, timeout=120)
if replay.returncode != 0:
    p.kill(); record.kill()
    sys.exit("installed stlio-replay failed: " + replay.stdout + replay.stderr)
time.sleep(1.0)
p.send_signal(signal.SIGTERM)
code = p.wait(timeout=30)
if code != 0:
    record.kill()
    sys.exit(f"installed stliod exited {code}: " + open(log_path).read())
if record.wait(timeout=30) != 0:
    sys.exit("installed stlio-record failed: " + open(work + "/record.log").read())
poses = open(work + "/rec/trajectory.tum").read().splitlines()
# 5 s at 10 Hz is 50 scans, each with odometry once the filter has initialised (50 here): the
# bound leaves room for a slower start, not for a daemon that publishes none.
if len(poses) < 35:
    sys.exit(f"the recorder got {len(poses)} odometry messages: " + open(log_path).read())
print(f"installed stliod: READY, {len(poses)} poses published and recorded")
PY
[ -s "$state/static_map.pcd" ] && [ -s "$state/trajectory.tum" ] || { echo "no state files"; exit 1; }
cmp -s "$state/trajectory.tum" "$work/rec/trajectory.tum" ||
  { echo "the recorded trajectory differs from the daemon's"; exit 1; }

# The Debian package of the same install (what docker/Dockerfile builds and installs): it
# builds, names its library dependencies, holds the unit, and apt accepts it.
(cd "$build" && cpack -G DEB -B "$work/package" > "$work/cpack.log" 2>&1) ||
  { cat "$work/cpack.log"; exit 1; }
deb=$(ls "$work"/package/stlio_*.deb)
dpkg-deb -f "$deb" Depends > "$work/depends.txt"
grep -q libddsc0debian "$work/depends.txt" || { echo "package lacks the DDS dependency"; exit 1; }
dpkg-deb -c "$deb" > "$work/contents.txt"
grep -q "lib/systemd/system/stliod.service" "$work/contents.txt" || { echo "no unit in the package"; exit 1; }
apt-get install -s "$deb" > "$work/apt.log" 2>&1 || { cat "$work/apt.log"; exit 1; }
echo "install ok: $prefix, $deb"
