#!/usr/bin/python3
"""Independent reference for stlio's bag reader and point-cloud decoder (run with Debian's
/usr/bin/python3: python3-rosbag, genpy, numpy).

  write_reference_bags.py generate OUT_DIR LUMINAR_BAG|none
      Writes reference bags (every case in none/bz2/lz4 compression), <case>.expected files with
      the values the C++ decoder must produce, manifest.txt, and luminar.expected decoded from the
      real Luminar recording with numpy.
  write_reference_bags.py verify BAG
      Checks a bag written by stlio's BagWriter (tests/io/test_bag_roundtrip.cpp) with rosbag:
      topics, types, MD5 sums against genpy's, header seq, and every value against the formula
      both sides share (roundtrip_formula.py). Exit status 0 when everything matches.
"""
import os
import sys
from fractions import Fraction

import numpy as np
import rosbag
from sensor_msgs.msg import Imu

import reference_clouds as rc
from reference_common import Expected

COMPRESSIONS = ("none", "bz2", "lz4")
MESSAGES_PER_CASE = 2

# name -> (topic, kind, convention, stamp position, builder(m) -> (msg, points, n, non_finite))
CASES = {
    "velodyne": ("/velodyne_points", "cloud", "time", "start", lambda m: rc.velodyne(m, False)),
    "velodyne_end": ("/velodyne_points", "cloud", "time", "end", lambda m: rc.velodyne(m, True)),
    "ouster": ("/os_cloud_node/points", "cloud", "t", "start", rc.ouster),
    "livox_offset": ("/livox/lidar", "cloud", "offset_time", "start",
                     lambda m: rc.livox_pc2(m, False)),
    "livox_timestamp": ("/livox/lidar", "cloud", "timestamp", "start",
                        lambda m: rc.livox_pc2(m, True)),
    "timestamp_ns": ("/hesai/pandar", "cloud", "timestamp", "start", rc.timestamp_ns),
    "livox_custom_v1": ("/livox/lidar", "livox", "offset_time", "start",
                        lambda m: rc.livox_custom(m, "livox_ros_driver")),
    "livox_custom_v2": ("/livox/lidar", "livox", "offset_time", "start",
                        lambda m: rc.livox_custom(m, "livox_ros_driver2")),
}


def imu_messages():
    msgs = []
    for k in range(5):
        msg = Imu()
        msg.header.seq = k
        msg.header.stamp = rc.stamp_of(1700000000_000000000 + k * 5_000_000)
        msg.header.frame_id = "imu_link"
        o = msg.orientation
        o.w, o.x, o.y, o.z = 0.5 + k * 0.125, -0.5, 0.25, 0.625
        msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z = 0.01 * k, -0.2, 3.0
        a = msg.linear_acceleration
        a.x, a.y, a.z = 0.1 * k, -0.05, 9.80665
        msg.orientation_covariance = [0.5 * k + i for i in range(9)]
        msg.angular_velocity_covariance = [0.0] * 9
        msg.linear_acceleration_covariance = [1e-3 * (i + k) for i in range(9)]
        msgs.append(msg)
    return msgs


def write_bags(out_dir, name, topic, messages):
    for compression in COMPRESSIONS:
        path = os.path.join(out_dir, "%s_%s.bag" % (name, compression))
        with rosbag.Bag(path, "w", compression=compression, chunk_threshold=64 * 1024) as bag:
            for msg in messages:
                stamp = msg.header.stamp
                bag.write(topic, msg, t=rc.stamp_of(stamp.to_nsec() + 1_000_000))


def generate_cases(out_dir):
    manifest = []
    for name, (topic, kind, convention, stamp, build) in CASES.items():
        expected, messages = Expected(), []
        for m in range(MESSAGES_PER_CASE):
            msg, points, n, non_finite = build(m)
            messages.append(msg)
            expected.scan(m, msg.header.stamp.to_nsec(), n, non_finite, points)
        write_bags(out_dir, name, topic, messages)
        expected.save(os.path.join(out_dir, name + ".expected"))
        manifest.append("case %s %s %s %s %s" % (name, topic, kind, convention, stamp))
    expected, messages = Expected(), imu_messages()
    for msg in messages:
        expected.imu(msg)
    write_bags(out_dir, "imu", "/imu/data", messages)
    expected.save(os.path.join(out_dir, "imu.expected"))
    manifest.append("case imu /imu/data imu none start")
    with open(os.path.join(out_dir, "manifest.txt"), "w") as f:
        f.write("\n".join(manifest) + "\n")


def luminar_expected(bag_path, out_path):
    """Decodes the real Luminar bag's absolute time_sec + time_nsec per point with numpy."""
    expected = Expected()
    with rosbag.Bag(bag_path) as bag:
        for m, (_, msg, _) in enumerate(bag.read_messages(topics=["/luminar_pointcloud"])):
            offsets = {f.name: f.offset for f in msg.fields}
            dtype = np.dtype({"names": ["x", "y", "z", "intensity", "sec", "nsec", "ring"],
                              "formats": ["<f4", "<f4", "<f4", "<f4", "<u4", "<u4", "<u2"],
                              "offsets": [offsets[k] for k in ("x", "y", "z", "intensity",
                                                               "time_sec", "time_nsec",
                                                               "laser_id")],
                              "itemsize": msg.point_step})
            a = np.frombuffer(msg.data, dtype=dtype, count=msg.width * msg.height)
            ns = a["sec"].astype(np.int64) * 10**9 + a["nsec"].astype(np.int64)
            finite = np.isfinite(a["x"]) & np.isfinite(a["y"]) & np.isfinite(a["z"])
            idx = np.flatnonzero(finite)
            t_fin = ns[finite]
            sample = sorted({int(idx[0]), int(idx[-1]), int(idx[np.argmin(t_fin)]),
                             int(idx[np.argmax(t_fin)])} | {int(i) for i in idx[::997]})
            points = [(i, float(a["x"][i]), float(a["y"][i]), float(a["z"][i]),
                       float(a["intensity"][i]), int(a["ring"][i]), Fraction(int(ns[i]), 10**9))
                      for i in sample]
            expected.scan(m, msg.header.stamp.to_nsec(), len(a), int((~finite).sum()), points,
                          start=Fraction(int(t_fin.min()), 10**9),
                          end=Fraction(int(t_fin.max()), 10**9))
    expected.save(out_path)


def main(argv):
    if len(argv) == 4 and argv[1] == "generate":
        os.makedirs(argv[2], exist_ok=True)
        generate_cases(argv[2])
        luminar_out = os.path.join(argv[2], "luminar.expected")
        if argv[3] != "none":
            luminar_expected(argv[3], luminar_out)
        elif os.path.exists(luminar_out):
            os.remove(luminar_out)
        return 0
    if len(argv) == 3 and argv[1] == "verify":
        import roundtrip_formula
        problems = roundtrip_formula.verify(argv[2])
        for p in problems:
            print("MISMATCH:", p)
        print("verified %s: %s" % (argv[2], "OK" if not problems else "%d problems" %
                                   len(problems)))
        return 1 if problems else 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
