"""Reference PointCloud2 / CustomMsg messages in real drivers' byte layouts, with the values the
C++ decoder must produce for them. Each builder returns (message, expected finite points,
input point count, non-finite count); times are absolute, as exact Fractions of seconds."""
import math
import struct
from fractions import Fraction

from sensor_msgs.msg import PointCloud2, PointField
import genpy

from reference_common import f32, livox_classes

F32, F64, U8, U16, U32 = PointField.FLOAT32, PointField.FLOAT64, PointField.UINT8, \
    PointField.UINT16, PointField.UINT32
NS = 10**9


def stamp_of(ns):
    return genpy.Time(ns // NS, ns % NS)


def cloud(fields, point_step, width, height, data, stamp_ns, row_step=None, frame="lidar"):
    msg = PointCloud2()
    msg.header.stamp = stamp_of(stamp_ns)
    msg.header.frame_id = frame
    msg.height, msg.width = height, width
    msg.fields = [PointField(name=n, offset=o, datatype=d, count=1) for n, o, d in fields]
    msg.is_bigendian = False
    msg.point_step = point_step
    msg.row_step = row_step if row_step is not None else width * point_step
    msg.data = bytes(data)
    msg.is_dense = False
    return msg


def velodyne(m, stamp_at_end):
    """VLP-16 layout: x y z intensity f32 @0..12, ring u16 @16, time f32 @18 (s), step 22."""
    rings, cols, step = 16, 60, 22
    stamp_ns = 1700000000_100000000 + m * 100_000_000
    data = bytearray(rings * cols * step)
    raw = []
    for c in range(cols):
        for r in range(rings):
            i = c * rings + r
            az, el = -2 * math.pi * c / cols, math.radians(-15 + 2 * r)
            rng = 5.0 + 0.37 * r + 0.05 * c + m
            x, y, z = (f32(rng * math.cos(el) * math.cos(az)), f32(rng * math.cos(el) *
                       math.sin(az)), f32(rng * math.sin(el)))
            intensity = f32(r * 3 + c * 0.5)
            t = f32(c * (0.1 / cols) + r * 2.304e-6)
            struct.pack_into("<ffffHf", data, i * step, x, y, z, intensity, r, t)
            raw.append((i, x, y, z, intensity, r, t))
    base = Fraction(stamp_ns, NS)
    if stamp_at_end:
        base -= Fraction(max(p[6] for p in raw))
    points = [p[:6] + (base + Fraction(p[6]),) for p in raw]
    fields = [("x", 0, F32), ("y", 4, F32), ("z", 8, F32), ("intensity", 12, F32),
              ("ring", 16, U16), ("time", 18, F32)]
    return cloud(fields, step, rings * cols, 1, data, stamp_ns), points, len(raw), 0


def ouster(m):
    """OS1 layout, organised 8 x 64, NaN non-returns, 16 bytes of padding after every row:
    x y z f32 @0/4/8, intensity f32 @16, t u32 @20 (ns), reflectivity u16 @24, ring u16 @26,
    ambient u16 @28, range u32 @32, point_step 48. Padding bytes hold garbage (0xCD)."""
    height, width, step = 8, 64, 48
    row_step = width * step + 16
    stamp_ns = 1700000000_200000000 + m * 100_000_000
    data = bytearray(b"\xcd" * (height * row_step))
    points, non_finite = [], 0
    for r in range(height):
        for c in range(width):
            i, off = r * width + c, r * row_step + c * step
            t = c * 1_562_500 + m
            az = -2 * math.pi * c / width
            rng = 3.0 + 0.2 * r + 0.01 * c
            if i % 7 == 3:
                x = y = z = float("nan")
                non_finite += 1
            else:
                x, y, z = f32(rng * math.cos(az)), f32(rng * math.sin(az)), f32(0.1 * r - 0.4)
            intensity = f32(100 + i * 0.75)
            struct.pack_into("<fff", data, off, x, y, z)
            struct.pack_into("<fIHHHxxI", data, off + 16, intensity, t, 7 * c, r, 11 * r,
                             int(rng * 1000))
            if not math.isnan(x):
                points.append((i, x, y, z, intensity, r, Fraction(stamp_ns + t, NS)))
    fields = [("x", 0, F32), ("y", 4, F32), ("z", 8, F32), ("intensity", 16, F32), ("t", 20, U32),
              ("reflectivity", 24, U16), ("ring", 26, U16), ("ambient", 28, U16),
              ("range", 32, U32)]
    msg = cloud(fields, step, width, height, data, stamp_ns, row_step=row_step)
    return msg, points, height * width, non_finite


def livox_pc2(m, absolute):
    """Livox PointCloud2: x y z intensity f32 @0..12, tag u8 @16, line u8 @17, then offset_time
    u32 @18 (ns, step 22) or timestamp f64 @18 (absolute s, step 26). The header stamp of the
    absolute variant deliberately disagrees with the points."""
    n, step = 600, (26 if absolute else 22)
    stamp_ns = 1700000000_300000000 + m * 100_000_000
    base_s = 1700000000.25 + m * 0.1
    data = bytearray(n * step)
    points = []
    for i in range(n):
        x, y, z = f32(10 + 0.01 * i), f32(2 * math.sin(0.1 * i)), f32(math.cos(0.07 * i))
        intensity, tag, line = f32(i % 256), (i % 3) * 16, i % 6
        struct.pack_into("<ffffBB", data, i * step, x, y, z, intensity, tag, line)
        if absolute:
            v = base_s + i * 1e-5
            struct.pack_into("<d", data, i * step + 18, v)
            t = Fraction(v)
        else:
            offset = i * 166_000 + m
            struct.pack_into("<I", data, i * step + 18, offset)
            t = Fraction(stamp_ns + offset, NS)
        points.append((i, x, y, z, intensity, line, t))
    time_field = ("timestamp", 18, F64) if absolute else ("offset_time", 18, U32)
    fields = [("x", 0, F32), ("y", 4, F32), ("z", 8, F32), ("intensity", 12, F32),
              ("tag", 16, U8), ("line", 17, U8), time_field]
    header_ns = stamp_ns + 900_000_000 if absolute else stamp_ns
    return cloud(fields, step, n, 1, data, header_ns), points, n, 0


def timestamp_ns(m):
    """Hesai-like, but `timestamp` f64 in nanoseconds (values > 1e12): x y z intensity f32
    @0..12, timestamp f64 @16, ring u16 @24, step 26. Values are multiples of 256 ns so that the
    float64 holds them exactly."""
    n, step = 400, 26
    base = 1700000000_000000000 + m * 100_000_000 * 256
    data = bytearray(n * step)
    points = []
    for i in range(n):
        x, y, z = f32(-4 + 0.02 * i), f32(1.5), f32(0.001 * i)
        intensity, ring = f32(i * 0.5), i % 32
        ns = base + i * 10240
        assert float(ns) == ns
        struct.pack_into("<ffffdH", data, i * step, x, y, z, intensity, float(ns), ring)
        points.append((i, x, y, z, intensity, ring, Fraction(ns, NS)))
    fields = [("x", 0, F32), ("y", 4, F32), ("z", 8, F32), ("intensity", 12, F32),
              ("timestamp", 16, F64), ("ring", 24, U16)]
    return cloud(fields, step, n, 1, data, 1600000000_000000000), points, n, 0


def livox_custom(m, package):
    """livox_ros_driver(2)/CustomMsg built with genpy.dynamic; point 5 is NaN."""
    msg_cls, point_cls = livox_classes(package)
    timebase = 1700000001_000000000 + m * 100_000_000
    msg = msg_cls()
    msg.header.stamp = stamp_of(timebase)
    msg.header.frame_id = "livox_frame"
    msg.timebase, msg.lidar_id, msg.rsvd = timebase, 3, bytes([1, 2, 3])
    points, non_finite = [], 0
    for k in range(96):
        p = point_cls()
        p.offset_time = k * 1_000_000 + m
        p.x, p.y, p.z = f32(20 - 0.1 * k), f32(0.3 * k), f32(-1.25)
        if k == 5:
            p.x = float("nan")
            non_finite += 1
        p.reflectivity, p.tag, p.line = (k * 2) % 256, k % 4 * 16, k % 6
        msg.points.append(p)
        if k != 5:
            points.append((k, p.x, p.y, p.z, float(p.reflectivity), p.line,
                           Fraction(timebase + p.offset_time, NS)))
    msg.point_num = len(msg.points)
    return msg, points, len(msg.points), non_finite
