"""The messages tests/io/test_bag_roundtrip.cpp writes with stlio's BagWriter, as a formula both
sides implement (all values dyadic, so C++ and Python compute them bit-identically), and the
check of such a bag with the reference rosbag implementation."""
import genpy.dynamic
import rosbag
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, PointCloud2

from reference_common import LIVOX_PACKAGES, livox_classes

RECEIVE_DELAY_NS = 1000
EXPECTED_TOPICS = {
    "/imu": ("sensor_msgs/Imu", 3),
    "/points": ("sensor_msgs/PointCloud2", 2),
    "/livox": ("livox_ros_driver/CustomMsg", 1),
    "/livox2": ("livox_ros_driver2/CustomMsg", 1),
    "/odom": ("nav_msgs/Odometry", 2),
}


def expected_imu(i):
    return {
        "stamp": 1700000000_000000000 + i * 5_000_000, "frame": "imu_link",
        "orientation": (0.5 + 0.125 * i, -0.5, 0.25, 0.625),  # w x y z
        "angular_velocity": (0.25 * i, -0.5, 3.0),
        "linear_acceleration": (0.125 * i, -0.0625, 9.8125),
        "orientation_covariance": [i + 0.5 * k for k in range(9)],
        "angular_velocity_covariance": [-0.25 * k for k in range(9)],
        "linear_acceleration_covariance": [0.125 * k + i for k in range(9)],
    }


def expected_cloud(j):
    fields = [("x", 0, 7, 1), ("y", 4, 7, 1), ("z", 8, 7, 1), ("intensity", 12, 7, 1),
              ("ring", 16, 4, 1), ("time", 18, 7, 1)]
    return {"stamp": 1700000000_050000000 + j * 100_000_000, "frame": "velodyne",
            "fields": fields, "height": 1, "width": 10, "point_step": 22, "row_step": 220,
            "data": bytes(((b * 7 + j) & 0xFF) for b in range(220)), "is_dense": True}


def expected_livox(k):
    stamp = 1700000000_200000000 + k * 50_000_000
    points = [(1000 * q + k, 0.5 * q, -0.25 * q, 1.5, 10 * q, q % 4, q % 6) for q in range(8)]
    return {"stamp": stamp, "frame": "livox_frame", "timebase": stamp, "point_num": 8,
            "lidar_id": 2 + k, "rsvd": bytes([7, 8, 9]), "points": points}


def expected_odom(o):
    return {
        "stamp": 1700000000_300000000 + o * 100_000_000, "frame": "odom", "child": "base_link",
        "position": (1.0 + o, 2.5, -3.75), "orientation": (0.875, 0.125 * o, -0.25, 0.5),
        "pose_covariance": [0.0625 * k + o for k in range(36)],
        "linear": (0.5, -0.5 * o, 0.25), "angular": (0.0625, 0.125, -0.1875 * o),
        "twist_covariance": [-0.5 * k for k in range(36)],
    }


def xyz(v):
    return (v.x, v.y, v.z)


def actual_imu(m):
    o = m.orientation
    return {"stamp": m.header.stamp.to_nsec(), "frame": m.header.frame_id,
            "orientation": (o.w, o.x, o.y, o.z), "angular_velocity": xyz(m.angular_velocity),
            "linear_acceleration": xyz(m.linear_acceleration),
            "orientation_covariance": list(m.orientation_covariance),
            "angular_velocity_covariance": list(m.angular_velocity_covariance),
            "linear_acceleration_covariance": list(m.linear_acceleration_covariance)}


def actual_cloud(m):
    return {"stamp": m.header.stamp.to_nsec(), "frame": m.header.frame_id,
            "fields": [(f.name, f.offset, f.datatype, f.count) for f in m.fields],
            "height": m.height, "width": m.width, "point_step": m.point_step,
            "row_step": m.row_step, "data": bytes(m.data), "is_dense": bool(m.is_dense)}


def actual_livox(m):
    points = [(p.offset_time, p.x, p.y, p.z, p.reflectivity, p.tag, p.line) for p in m.points]
    return {"stamp": m.header.stamp.to_nsec(), "frame": m.header.frame_id,
            "timebase": m.timebase, "point_num": m.point_num, "lidar_id": m.lidar_id,
            "rsvd": bytes(m.rsvd), "points": points}


def actual_odom(m):
    p, t = m.pose.pose, m.twist.twist
    q = p.orientation
    return {"stamp": m.header.stamp.to_nsec(), "frame": m.header.frame_id,
            "child": m.child_frame_id, "position": xyz(p.position),
            "orientation": (q.w, q.x, q.y, q.z), "pose_covariance": list(m.pose.covariance),
            "linear": xyz(t.linear), "angular": xyz(t.angular),
            "twist_covariance": list(m.twist.covariance)}


def reference_md5(datatype):
    for package in LIVOX_PACKAGES:
        if datatype == package + "/CustomMsg":
            return livox_classes(package)[0]._md5sum
    return {"sensor_msgs/Imu": Imu, "sensor_msgs/PointCloud2": PointCloud2,
            "nav_msgs/Odometry": Odometry}[datatype]._md5sum


def check_connections(bag, problems):
    info = bag.get_type_and_topic_info()
    if set(info.topics) != set(EXPECTED_TOPICS):
        problems.append("topics %s, expected %s" % (sorted(info.topics), sorted(EXPECTED_TOPICS)))
    for topic, (datatype, count) in EXPECTED_TOPICS.items():
        t = info.topics.get(topic)
        if t is not None and (t.msg_type, t.message_count) != (datatype, count):
            problems.append("%s: %s x%d, expected %s x%d" % (topic, t.msg_type, t.message_count,
                                                             datatype, count))
    for conn in bag._connections.values():
        want = reference_md5(conn.datatype)
        if conn.md5sum != want:
            problems.append("%s: md5 %s, genpy computes %s" % (conn.topic, conn.md5sum, want))
        parsed = genpy.dynamic.generate_dynamic(conn.datatype, conn.msg_def)[conn.datatype]
        if parsed._md5sum != conn.md5sum:
            problems.append("%s: the written definition hashes to %s, not the written md5 %s" %
                            (conn.topic, parsed._md5sum, conn.md5sum))


def verify(path):
    problems = []
    formulas = {"/imu": (expected_imu, actual_imu), "/points": (expected_cloud, actual_cloud),
                "/livox": (lambda n: expected_livox(0), actual_livox),
                "/livox2": (lambda n: expected_livox(1), actual_livox),
                "/odom": (expected_odom, actual_odom)}
    with rosbag.Bag(path) as bag:
        check_connections(bag, problems)
        seen = {}
        for topic, msg, t in bag.read_messages():
            n = seen.get(topic, 0)
            seen[topic] = n + 1
            if topic not in formulas:
                continue
            expected_of, actual_of = formulas[topic]
            want, got = expected_of(n), actual_of(msg)
            for key in want:
                if want[key] != got[key]:
                    problems.append("%s #%d %s: %r, expected %r" % (topic, n, key, got[key],
                                                                   want[key]))
            if msg.header.seq != n:
                problems.append("%s #%d: header.seq %d, expected %d" % (topic, n, msg.header.seq,
                                                                        n))
            if t.to_nsec() != want["stamp"] + RECEIVE_DELAY_NS:
                problems.append("%s #%d: receive time %d" % (topic, n, t.to_nsec()))
    return problems
