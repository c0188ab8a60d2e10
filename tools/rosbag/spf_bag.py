#!/usr/bin/env python3
"""ROS 1 / ROS 2 bags <-> the dataset-folder layout that `spf import` reads (docs/import.md).

    spf_bag.py to-dataset BAG OUT_DIR [--lidar-topic T] [--odom-topic T] [--rtk-topic T]
                                      [--gps-topic T] [--depth-topic T] [--color-topic T]
                                      [--mask-topic T] [--depth-info-topic T]
                                      [--color-info-topic T] [--base-frame F] [--max-age S]
    spf_bag.py from-dataset DATASET_DIR BAG --format ros1|ros2|ros2-mcap
                                      [--lidar-pose x,y,z,yaw,pitch,roll] [--camera camera.yaml]
                                      [--gps-fixes noisy_gps.csv] [--gps-offset E,N]

`to-dataset` is what `spf import BAG` runs; `from-dataset` writes a recording in the folder
layout (e.g. `spf simulate --dataset`) as a bag, with the same library (rosbags).

Bags are read with rosbags (pure Python, no ROS install). Messages are timed by their header
stamps. Exit code 1 with `error: ...` on stderr for every problem of the input.
"""

import argparse
import json
import math
import os
import sys
from decimal import Decimal
from pathlib import Path

import numpy as np

try:
    from rosbags.highlevel import AnyReader, AnyReaderError
    from rosbags.typesys import Stores, get_typestore, get_types_from_msg
except ImportError as e:  # pragma: no cover - reported to the user
    sys.exit("error: the Python package rosbags is missing (%s): run bash scripts/setup.sh" % e)

LASER = "sensor_msgs/msg/LaserScan"
ODOM = "nav_msgs/msg/Odometry"
FIX = "sensor_msgs/msg/NavSatFix"
IMAGE = "sensor_msgs/msg/Image"
COMPRESSED = "sensor_msgs/msg/CompressedImage"
INFO = "sensor_msgs/msg/CameraInfo"
TF = "tf2_msgs/msg/TFMessage"
GBAS_FIX = 2  # NavSatStatus.STATUS_GBAS_FIX: RTK / ground-based augmentation
RTK_SIGMA_M = 0.1  # a fix topic stating at most this 1-sigma is RTK-grade


class BagError(Exception):
    pass


def norm_type(t):
    """'sensor_msgs/LaserScan' (ROS 1 spelling) -> 'sensor_msgs/msg/LaserScan'."""
    parts = t.split("/")
    return "/".join([parts[0], "msg", parts[1]]) if len(parts) == 2 else t


def stamp_ns(msg, logtime):
    s = msg.header.stamp
    ns = int(s.sec) * 1_000_000_000 + int(s.nanosec)
    return ns if ns > 0 else logtime


# ---------------------------------------------------------------- rigid transforms
def quat_to_matrix(x, y, z, w):
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if not n > 0:
        raise BagError("a TF rotation quaternion has zero norm")
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def matrix_to_quat(r):
    w = math.sqrt(max(0.0, 1 + r[0, 0] + r[1, 1] + r[2, 2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1 + r[0, 0] - r[1, 1] - r[2, 2])) / 2, r[2, 1] - r[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1 - r[0, 0] + r[1, 1] - r[2, 2])) / 2, r[0, 2] - r[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1 - r[0, 0] - r[1, 1] + r[2, 2])) / 2, r[1, 0] - r[0, 1])
    return x, y, z, w


def ypr_to_matrix(yaw, pitch, roll):
    """MRPT's CPose3D rotation: Rz(yaw) Ry(pitch) Rx(roll), radians."""
    cy, sy, cp, sp, cr, sr = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch), math.cos(roll), math.sin(roll)
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr]])


def matrix_to_ypr(r):
    pitch = math.atan2(-r[2, 0], math.hypot(r[0, 0], r[1, 0]))
    yaw = math.atan2(r[1, 0], r[0, 0])
    roll = math.atan2(r[2, 1], r[2, 2])
    return yaw, pitch, roll


def make_tf(t, r):
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = r, t
    return m


def pose6_to_tf(v):
    """[x, y, z, yaw, pitch, roll] (m, degrees) -> 4x4."""
    d = math.pi / 180
    return make_tf(v[:3], ypr_to_matrix(v[3] * d, v[4] * d, v[5] * d))


def tf_to_pose6(m):
    """4x4 -> [x, y, z, yaw, pitch, roll] (m, degrees), to 12 significant digits: far below any
    mount's calibration, and it removes the 1e-16 round-off of the quaternion round trip, so a
    mount given as decimals (a URDF, --lidar-pose) comes back as the same numbers."""
    yaw, pitch, roll = matrix_to_ypr(m[:3, :3])
    d = 180 / math.pi
    return [float("%.12g" % v) + 0.0 for v in (m[0, 3], m[1, 3], m[2, 3], yaw * d, pitch * d, roll * d)]


# A camera's optical frame (z forward, x right, y down) in MRPT's sensor frame (x forward).
OPTICAL_IN_BODY = make_tf([0, 0, 0], np.array([[0, 0, 1], [-1, 0, 0], [0, -1, 0]], dtype=float))


class TfTree:
    """Static transforms (the mounts): the first transform seen for each child frame."""

    def __init__(self):
        self.parent = {}

    def add(self, msg):
        for t in msg.transforms:
            child = t.child_frame_id.lstrip("/")
            if child in self.parent:
                continue
            tr, q = t.transform.translation, t.transform.rotation
            self.parent[child] = (t.header.frame_id.lstrip("/"),
                                  make_tf([tr.x, tr.y, tr.z], quat_to_matrix(q.x, q.y, q.z, q.w)))

    def _to_root(self, frame):
        m, seen = np.eye(4), set()
        while frame in self.parent:
            if frame in seen:
                raise BagError("the TF tree has a cycle through frame '%s'" % frame)
            seen.add(frame)
            p, t = self.parent[frame]
            m = t @ m
            frame = p
        return frame, m

    def lookup(self, base, frame):
        """Pose of `frame` in `base`, or None when they are not connected."""
        base, frame = base.lstrip("/"), frame.lstrip("/")
        if base == frame:
            return np.eye(4)
        rb, mb = self._to_root(base)
        rf, mf = self._to_root(frame)
        if rb != rf:
            return None
        return np.linalg.inv(mb) @ mf


# ---------------------------------------------------------------- reading
def open_reader(path):
    p = Path(path)
    if not p.exists():
        raise BagError("%s: no such bag file or folder" % path)
    try:
        reader = AnyReader([p], default_typestore=get_typestore(Stores.ROS2_HUMBLE))
        reader.open()
    except (AnyReaderError, Exception) as e:  # rosbags raises several reader errors
        raise BagError("%s: cannot read the bag: %s" % (path, e)) from e
    return reader


def topics_by_type(reader):
    out = {}
    for c in reader.connections:
        out.setdefault(c.topic, norm_type(c.msgtype))
    return out


def choose(topics, wanted_types, option, given, what, required=True):
    """The topic of one of `wanted_types`: `given`, or the only one in the bag."""
    listing = ", ".join("%s (%s)" % (t, ty) for t, ty in sorted(topics.items())) or "none"
    if given:
        if given not in topics:
            raise BagError("%s %s: no such topic in the bag (topics: %s)" % (option, given, listing))
        if topics[given] not in wanted_types:
            raise BagError("%s %s: the topic is %s, expected %s" % (option, given, topics[given], " or ".join(wanted_types)))
        return given
    cands = sorted(t for t, ty in topics.items() if ty in wanted_types)
    if not cands:
        if required:
            raise BagError("no %s topic (%s) in the bag (topics: %s)" % (what, " or ".join(wanted_types), listing))
        return None
    if len(cands) > 1:
        raise BagError("%d %s topics (%s): choose one with %s" % (len(cands), what, ", ".join(cands), option))
    return cands[0]


def fix_sigma(msg):
    """Stated horizontal 1-sigma per axis [m] (RMS of the east and north variances), or None."""
    if msg.position_covariance_type == 0:
        return None
    c = msg.position_covariance
    v = (float(c[0]) + float(c[4])) / 2
    return math.sqrt(v) if v >= 0 and math.isfinite(v) else None


def is_rtk(fixes):
    """A fix topic is RTK-grade when most fixes say GBAS_FIX or state <= 0.1 m."""
    if not fixes:
        return False
    good = sum(1 for f in fixes if f["status"] == GBAS_FIX or (f["sigma"] is not None and f["sigma"] <= RTK_SIGMA_M))
    return good * 2 > len(fixes)


def latest(series, t, max_age_ns):
    """Index of the last element of a time-sorted series at or before t, at most max_age old."""
    lo, hi = 0, len(series)
    while lo < hi:
        mid = (lo + hi) // 2
        if series[mid][0] <= t:
            lo = mid + 1
        else:
            hi = mid
    i = lo - 1
    return i if i >= 0 and t - series[i][0] <= max_age_ns else None


def nearest(series, t, max_dt_ns):
    i = latest(series, t, 1 << 62)
    best = None
    for j in ([i, i + 1] if i is not None else [0]):
        if 0 <= j < len(series) and abs(series[j][0] - t) <= max_dt_ns:
            if best is None or abs(series[j][0] - t) < abs(series[best][0] - t):
                best = j
    return best


def write_pnm(path, msg):
    """sensor_msgs/Image -> PGM/PPM (OpenCV reads both, 16-bit PGM as CV_16U)."""
    enc = msg.encoding.lower()
    h, w = int(msg.height), int(msg.width)
    data = np.frombuffer(bytes(msg.data), dtype=np.uint8)
    if enc in ("16uc1", "mono16"):
        px = data.reshape(h, int(msg.step))[:, : 2 * w].copy().view(">u2" if msg.is_bigendian else "<u2")
        body, magic, maxval = px.astype(">u2").tobytes(), "P5", 65535
    elif enc in ("8uc1", "mono8"):
        body, magic, maxval = data.reshape(h, int(msg.step))[:, :w].tobytes(), "P5", 255
    elif enc in ("rgb8", "bgr8", "8uc3"):
        px = data.reshape(h, int(msg.step))[:, : 3 * w].reshape(h, w, 3)
        if enc == "bgr8":
            px = px[:, :, ::-1]
        body, magic, maxval = px.tobytes(), "P6", 255
    elif enc == "32fc1":
        m = data.reshape(h, int(msg.step))[:, : 4 * w].copy().view(">f4" if msg.is_bigendian else "<f4")
        mm = np.where(np.isfinite(m), np.clip(np.rint(m * 1000.0), 0, 65535), 0).astype(">u2")
        body, magic, maxval = mm.tobytes(), "P5", 65535  # metres -> millimetres
    else:
        raise BagError("image encoding '%s' is not supported (16UC1/mono16, 32FC1, mono8, rgb8, bgr8)" % msg.encoding)
    path = path.with_suffix(".pgm" if magic == "P5" else ".ppm")
    with open(path, "wb") as f:
        f.write(b"%s\n%d %d\n%d\n" % (magic.encode(), w, h, maxval))
        f.write(body)
    return path


def write_image(path, msg, msgtype):
    if msgtype == COMPRESSED:
        fmt = msg.format.lower()
        if "compresseddepth" in fmt:
            raise BagError("compressedDepth images are not supported: record the depth as a raw 16UC1 Image")
        ext = ".png" if "png" in fmt else ".jpg"
        path = path.with_suffix(ext)
        path.write_bytes(bytes(msg.data))
        return path
    return write_pnm(path, msg)


def intrinsics_yaml(key, info):
    k = getattr(info, "k", None)
    if k is None:
        k = info.K
    d = list(getattr(info, "d", None) if getattr(info, "d", None) is not None else info.D)
    d = (d + [0.0] * 5)[:5]
    return ("%s:\n  width: %d\n  height: %d\n  fx: %r\n  fy: %r\n  cx: %r\n  cy: %r\n  dist: [%s]\n"
            % (key, info.width, info.height, float(k[0]), float(k[4]), float(k[2]), float(k[5]),
               ", ".join("%r" % float(v) for v in d)))


def to_dataset(a):
    reader = open_reader(a.bag)
    try:
        return _to_dataset(a, reader)
    except BagError:
        raise
    except Exception as e:  # a truncated or corrupt bag fails while iterating
        raise BagError("%s: cannot read the bag: %s: %s" % (a.bag, type(e).__name__, e)) from e
    finally:
        reader.close()


def _to_dataset(a, reader):
    topics = topics_by_type(reader)
    lidar_t = choose(topics, [LASER], "--lidar-topic", a.lidar_topic, "LaserScan")
    odom_t = choose(topics, [ODOM], "--odom-topic", a.odom_topic, "Odometry")
    fix_topics = sorted(t for t, ty in topics.items() if ty == FIX)
    for opt, given in (("--rtk-topic", a.rtk_topic), ("--gps-topic", a.gps_topic)):
        if given:
            choose(topics, [FIX], opt, given, "NavSatFix")
    if not fix_topics:
        raise BagError("no NavSatFix topic in the bag (topics: %s)" % ", ".join(sorted(topics)))
    depth_t = choose(topics, [IMAGE, COMPRESSED], "--depth-topic", a.depth_topic, "depth image", required=False) \
        if a.depth_topic else _guess(topics, [IMAGE, COMPRESSED], "depth")
    mask_t = choose(topics, [IMAGE], "--mask-topic", a.mask_topic, "mask image", required=False) \
        if a.mask_topic else _guess(topics, [IMAGE], "mask", exclude={depth_t})
    color_t = choose(topics, [IMAGE, COMPRESSED], "--color-topic", a.color_topic, "colour image", required=False) \
        if a.color_topic else _guess(topics, [IMAGE, COMPRESSED], ("color", "rgb"), exclude={depth_t, mask_t})
    dinfo_t = choose(topics, [INFO], "--depth-info-topic", a.depth_info_topic, "CameraInfo", required=False) \
        if a.depth_info_topic else _guess(topics, [INFO], "depth")
    cinfo_t = choose(topics, [INFO], "--color-info-topic", a.color_info_topic, "CameraInfo", required=False) \
        if a.color_info_topic else _guess(topics, [INFO], ("color", "rgb"))

    wanted = {lidar_t, odom_t, *fix_topics} | {t for t in (depth_t, color_t, mask_t, dinfo_t, cinfo_t) if t}
    tf_topics = {t for t, ty in topics.items() if ty == TF}
    conns = [c for c in reader.connections if c.topic in wanted | tf_topics]

    scans, odoms, fixes, tf = [], [], {t: [] for t in fix_topics}, TfTree()
    images = {t: [] for t in (depth_t, color_t, mask_t) if t}
    infos = {}
    base_frame = a.base_frame
    out = Path(a.out)
    for sub in ("lidar", "depth", "rgb", "masks"):
        (out / sub).mkdir(parents=True, exist_ok=True)
    img_count = 0
    for conn, logtime, raw in reader.messages(connections=conns):
        msg = reader.deserialize(raw, conn.msgtype)
        ty = norm_type(conn.msgtype)
        if ty == TF:
            tf.add(msg)
            continue
        t = stamp_ns(msg, logtime)
        if conn.topic == lidar_t:
            scans.append((t, msg))
        elif conn.topic == odom_t:
            p, q = msg.pose.pose.position, msg.pose.pose.orientation
            odoms.append((t, tuple(float(v) for v in (p.x, p.y, p.z, q.x, q.y, q.z, q.w))))
            if base_frame is None and msg.child_frame_id:
                base_frame = msg.child_frame_id.lstrip("/")
        elif conn.topic in fixes:
            fixes[conn.topic].append((t, {"lat": float(msg.latitude), "lon": float(msg.longitude), "alt": float(msg.altitude),
                                          "status": int(msg.status.status), "sigma": fix_sigma(msg)}))
        elif conn.topic in images:
            # Images are written as they come (they do not fit in memory), named by stamp.
            img_count += 1
            sub = "depth" if conn.topic == depth_t else "rgb" if conn.topic == color_t else "masks"
            path = write_image(out / sub / ("%s_%019d" % (sub, t)), msg, ty)
            images[conn.topic].append((t, path.relative_to(out).as_posix()))
        elif conn.topic in (dinfo_t, cinfo_t) and conn.topic not in infos:
            infos[conn.topic] = msg
    base_frame = base_frame or "base_link"

    for name, series in (("LaserScan", scans), ("Odometry", odoms)):
        if not series:
            raise BagError("the %s topic has no messages" % name)
    for s in [scans, odoms, *fixes.values(), *images.values()]:
        s.sort(key=lambda e: e[0])

    # Which fix topic is the RTK ground truth, which the filter's GPS.
    for tpc in fix_topics:
        fixes[tpc] = [f for f in fixes[tpc] if f[1]["status"] >= 0 and all(math.isfinite(f[1][k]) for k in ("lat", "lon"))]
    rtk_t, gps_t = a.rtk_topic, a.gps_topic
    if not rtk_t and not gps_t:
        rtk_like = [t for t in fix_topics if is_rtk([f[1] for f in fixes[t]])]
        others = [t for t in fix_topics if t not in rtk_like]
        if len(rtk_like) > 1 or len(others) > 1:
            raise BagError("%d NavSatFix topics (%s): say which is the RTK ground truth (--rtk-topic) and which the "
                           "GPS given to the filter (--gps-topic)" % (len(fix_topics), ", ".join(fix_topics)))
        rtk_t = rtk_like[0] if rtk_like else None
        gps_t = others[0] if others else None
    elif rtk_t and not gps_t:
        rest = [t for t in fix_topics if t != rtk_t]
        gps_t = rest[0] if len(rest) == 1 else None
        if len(rest) > 1:
            raise BagError("several NavSatFix topics besides --rtk-topic %s (%s): choose the filter's with --gps-topic"
                           % (rtk_t, ", ".join(rest)))
    elif gps_t and not rtk_t:
        rest = [t for t in fix_topics if t != gps_t and is_rtk([f[1] for f in fixes[t]])]
        rtk_t = rest[0] if len(rest) == 1 else None
    if rtk_t == gps_t:
        raise BagError("--rtk-topic and --gps-topic name the same topic %s" % rtk_t)
    for tpc in (rtk_t, gps_t):
        if tpc and not fixes[tpc]:
            raise BagError("the NavSatFix topic %s has no valid fix (all NO_FIX or non-finite)" % tpc)
    truth_t = rtk_t or gps_t  # without RTK the recorded fixes fill the required position columns

    max_age = int(a.max_age * 1e9)
    cam_dt = int(a.camera_max_dt * 1e9)
    fields = ("index,timestamp,rgb_image,depth_image,mask_image,lidar_csv,latitude,longitude,altitude,odom_pos_x,"
              "odom_pos_y,odom_pos_z,odom_orient_x,odom_orient_y,odom_orient_z,odom_orient_w")
    if gps_t:
        fields += ",gps_latitude,gps_longitude,gps_altitude,gps_sigma"
    dropped = {"no odometry yet": 0, "no fix yet": 0, "repeated stamp": 0}
    used_depth = set()
    rows, last_t = [], None
    for t, scan in scans:
        if last_t is not None and t <= last_t:
            dropped["repeated stamp"] += 1
            continue
        oi = latest(odoms, t, max_age)
        if oi is None:
            dropped["no odometry yet"] += 1
            continue
        ti = latest(fixes[truth_t], t, max_age)
        gi = latest(fixes[gps_t], t, max_age) if gps_t else None
        if ti is None or (gps_t and gi is None):
            dropped["no fix yet"] += 1
            continue
        rows.append((t, scan, odoms[oi][1], fixes[truth_t][ti][1], fixes[gps_t][gi][1] if gi is not None else None))
        last_t = t

    if not rows:
        raise BagError("no frame: no LaserScan has odometry and a fix within --max-age %.3g s before it" % a.max_age)

    # Each depth image goes to the frame nearest in time (within --camera-max-dt).
    frame_of_depth = {}
    if depth_t:
        row_times = [(r[0], None) for r in rows]
        for k, (t, path) in enumerate(images[depth_t]):
            j = nearest(row_times, t, cam_dt)
            if j is not None and (j not in used_depth or
                                  abs(images[depth_t][frame_of_depth[j]][0] - rows[j][0]) > abs(t - rows[j][0])):
                frame_of_depth[j] = k
                used_depth.add(j)

    with open(out / "data.csv", "w") as csv:
        csv.write(fields + "\n")
        for i, (t, scan, od, truth, gps) in enumerate(rows):
            lidar_rel = "lidar/lidar_%05d.csv" % i
            write_lidar_csv(out / lidar_rel, scan)
            depth_rel = rgb_rel = mask_rel = ""
            if i in frame_of_depth:
                dt_, depth_rel = images[depth_t][frame_of_depth[i]]
                for tpc, name in ((color_t, "rgb"), (mask_t, "mask")):
                    if tpc:
                        j = nearest(images[tpc], dt_, cam_dt)
                        if j is not None:
                            if name == "rgb":
                                rgb_rel = images[tpc][j][1]
                            else:
                                mask_rel = images[tpc][j][1]
            line = "%d,%d.%09d,%s,%s,%s,%s,%r,%r,%r,%r,%r,%r,%r,%r,%r,%r" % (
                i, t // 1_000_000_000, t % 1_000_000_000, rgb_rel, depth_rel, mask_rel, lidar_rel,
                truth["lat"], truth["lon"], truth["alt"], *od)
            if gps_t:
                line += ",%r,%r,%r,%r" % (gps["lat"], gps["lon"], gps["alt"],
                                                gps["sigma"] if gps["sigma"] is not None else -1.0)
            csv.write(line + "\n")

    # Mounts from TF (static transforms from the base frame to the sensors' frames).
    meta = {"bag": str(a.bag), "base_frame": base_frame, "frames": len(rows), "scans": len(scans),
            "dropped": dropped, "topics": {"lidar": lidar_t, "odometry": odom_t, "rtk": rtk_t, "gps": gps_t,
                                           "depth": depth_t, "color": color_t, "mask": mask_t,
                                           "depth_info": dinfo_t, "color_info": cinfo_t},
            "ground_truth": rtk_t is not None, "recorded_gps": gps_t is not None,
            "camera_frames": len(frame_of_depth), "images_written": img_count}
    lidar_frame = scans[0][1].header.frame_id.lstrip("/")
    m = tf.lookup(base_frame, lidar_frame) if lidar_frame else None
    meta["lidar_frame"] = lidar_frame
    meta["lidar_pose"] = tf_to_pose6(m) if m is not None else None
    if gps_t and not rtk_t:
        sig = [f[1]["sigma"] for f in fixes[gps_t] if f[1]["sigma"] is not None]
        meta["gps_sigma_median"] = float(np.median(sig)) if sig else None
    if depth_t and dinfo_t in infos:
        meta["camera_yaml"] = write_camera_yaml(out, infos, dinfo_t, cinfo_t, tf, base_frame)
    (out / "bag.json").write_text(json.dumps(meta, indent=1) + "\n")
    return 0


def _guess(topics, types, words, exclude=()):
    """The topic of one of `types` whose name contains one of `words` (e.g. 'depth'), if any."""
    words = (words,) if isinstance(words, str) else words
    c = sorted(t for t, ty in topics.items()
               if ty in types and t not in exclude and any(w in t.lower() for w in words))
    if len(c) > 1:
        raise BagError("%d topics could be the %s stream (%s): choose one with the matching --*-topic option"
                       % (len(c), words[0], ", ".join(c)))
    return c[0] if c else None


def write_camera_yaml(out, infos, dinfo_t, cinfo_t, tf, base_frame):
    dinfo = infos[dinfo_t]
    cinfo = infos.get(cinfo_t) if cinfo_t else None
    text = "# from the bag's CameraInfo and TF (spf import)\nname: bag\n" + intrinsics_yaml("depth", dinfo)
    text += intrinsics_yaml("color", cinfo if cinfo is not None else dinfo)
    dframe = dinfo.header.frame_id.lstrip("/")
    m = tf.lookup(base_frame, dframe)
    if m is None:
        raise BagError("no TF from the base frame '%s' to the depth camera's frame '%s': give the camera's mount "
                       "with --camera FILE" % (base_frame, dframe))
    # CameraInfo frames are optical frames (z forward); MRPT's sensor pose looks along +x.
    text += "sensor_pose: [%s]\n" % ", ".join("%r" % v for v in tf_to_pose6(m @ np.linalg.inv(OPTICAL_IN_BODY)))
    if cinfo is not None:
        mc = tf.lookup(dframe, cinfo.header.frame_id.lstrip("/"))
        if mc is not None:  # colour optical frame in the depth optical frame, as MRPT body frames
            text += "color_from_depth: [%s]\n" % ", ".join(
                "%r" % v for v in tf_to_pose6(OPTICAL_IN_BODY @ mc @ np.linalg.inv(OPTICAL_IN_BODY)))
    (out / "camera.yaml").write_text(text)
    return "camera.yaml"


def scan_geometry(s):
    """(angle_min, angle_max, increment) of a LaserScan, whose angles are float32. When angle_max
    is angle_min + (n - 1) increments to float32 precision, the end angles define the scan: the
    increment is their span / (n - 1) and angle_min is written so that the importer's centre
    (angle_min + (n - 1) increment / 2) is the ends' midpoint. Rounding the increment alone to
    float32 and multiplying it by n - 1 would move the last beam by up to (n - 1)/2 float32 units
    of the increment (1e-7 rad for 1000 beams) and turn a symmetric scan off-centre."""
    n = len(s.ranges)
    amin, amax, inc = float(s.angle_min), float(s.angle_max), float(s.angle_increment)
    if n < 2:
        return amin, amax, inc
    tol = (n - 1) * float(np.spacing(np.float32(inc))) + 2 * float(np.spacing(np.float32(max(abs(amin), abs(amax)))))
    if abs((amax - amin) - (n - 1) * inc) > tol:
        return amin, amax, inc  # not n - 1 increments apart: the increment as given
    inc = (amax - amin) / (n - 1)
    span = float(n - 1) * inc  # as the importer computes the aperture
    lo = 0.5 * (amin + amax) - 0.5 * span
    return lo, lo + span, inc


def write_lidar_csv(path, s):
    n = len(s.ranges)
    amin, amax, inc = scan_geometry(s)
    lines = ["# angle_min_rad,%r" % amin, "# angle_max_rad,%r" % amax,
             "# angle_increment_rad,%r" % inc, "# time_increment_s,%r" % float(s.time_increment),
             "# scan_time_s,%r" % float(s.scan_time), "# range_min_m,%r" % float(s.range_min),
             "# range_max_m,%r" % float(s.range_max), "beam_index,angle_rad,range_m,intensity"]
    inten = s.intensities if len(s.intensities) == n else None
    for i in range(n):
        lines.append("%d,%r,%r,%s" % (i, amin + i * inc, float(s.ranges[i]), "%r" % float(inten[i]) if inten is not None else ""))
    path.write_text("\n".join(lines) + "\n")


# ---------------------------------------------------------------- writing (from a dataset folder)
def read_gps_fixes(path):
    """noisy_gps.csv (spf simulate --dataset): timestamp -> (lat, lon, alt, sigma), exact."""
    out = {}
    lines = Path(path).read_text().splitlines()
    if not lines or not lines[0].startswith("timestamp,latitude,longitude,altitude,sigma_m"):
        raise BagError("%s: expected the header timestamp,latitude,longitude,altitude,sigma_m,..." % path)
    for k, line in enumerate(lines[1:], 2):
        f = line.split(",")
        if len(f) < 5:
            raise BagError("%s:%d: expected timestamp,latitude,longitude,altitude,sigma_m" % (path, k))
        out[int(Decimal(f[0]) * 10**9)] = tuple(float(v) for v in f[1:5])
    return out

TF_MSG = "geometry_msgs/TransformStamped[] transforms\n"


def read_lidar_csv(path):
    head, rows = {}, []
    for line in Path(path).read_text().splitlines():
        if line.startswith("#"):
            k, v = line[1:].strip().split(",", 1)
            head[k] = float(v)
        elif line and not line.startswith("beam_index"):
            f = line.split(",")
            rows.append((float(f[2]), float(f[3]) if len(f) > 3 and f[3] else None))
    return head, rows


def read_camera_yaml(path):
    """The few keys of a camera YAML this writer needs (flat 'key: value' / 'key: [..]' lines)."""
    cam, section = {}, None
    for line in Path(path).read_text().splitlines():
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        key, _, val = line.strip().partition(":")
        val = val.strip()
        if not line.startswith(" ") and not val:
            section = key
            cam[key] = {}
            continue
        if val.startswith("["):
            val = [float(x) for x in val.strip("[]").split(",") if x.strip()]
        else:
            try:
                val = float(val)
            except ValueError:
                pass
        (cam[section] if line.startswith(" ") and section else cam)[key] = val
    return cam


def from_dataset(a):
    from rosbags.rosbag1 import Writer as Writer1
    from rosbags.rosbag2 import StoragePlugin, Writer as Writer2
    from PIL import Image as PilImage  # reads the folder's PNGs (writer only)

    ds = Path(a.dataset)
    if not (ds / "data.csv").exists():
        raise BagError("%s: no data.csv" % ds)
    ros1 = a.format == "ros1"
    ts = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE)
    if ros1:
        ts.register(get_types_from_msg(TF_MSG, TF))
    M = ts.types
    lidar_pose = [float(v) for v in a.lidar_pose.split(",")] if a.lidar_pose else [0.0] * 6
    cam = read_camera_yaml(a.camera) if a.camera else None
    if os.path.exists(a.bag):
        raise BagError("%s exists" % a.bag)
    writer = Writer1(a.bag) if ros1 else Writer2(a.bag, version=9, storage_plugin=(
        StoragePlugin.MCAP if a.format == "ros2-mcap" else StoragePlugin.SQLITE3))

    def ser(msg, ty):
        return ts.serialize_ros1(msg, ty) if ros1 else ts.serialize_cdr(msg, ty)

    def header(t, frame, seq=0):
        stamp = M["builtin_interfaces/msg/Time"](sec=t // 1_000_000_000, nanosec=t % 1_000_000_000)
        return M["std_msgs/msg/Header"](seq=seq, stamp=stamp, frame_id=frame) if ros1 else \
            M["std_msgs/msg/Header"](stamp=stamp, frame_id=frame)

    def transform(t, parent, child, m):
        q = matrix_to_quat(m[:3, :3])
        return M["geometry_msgs/msg/TransformStamped"](
            header=header(t, parent), child_frame_id=child, transform=M["geometry_msgs/msg/Transform"](
                translation=M["geometry_msgs/msg/Vector3"](x=m[0, 3], y=m[1, 3], z=m[2, 3]),
                rotation=M["geometry_msgs/msg/Quaternion"](x=q[0], y=q[1], z=q[2], w=q[3])))

    def image(t, frame, arr, enc):
        h, w = arr.shape[:2]
        data = np.ascontiguousarray(arr).view(np.uint8).reshape(-1)
        return M["sensor_msgs/msg/Image"](header=header(t, frame), height=h, width=w, encoding=enc, is_bigendian=0,
                                          step=data.size // h, data=data)

    def info(t, frame, c):
        fx, fy, cx, cy = c["fx"], c["fy"], c["cx"], c["cy"]
        k = np.array([fx, 0, cx, 0, fy, cy, 0, 0, 1], dtype=np.float64)
        p = np.array([fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0], dtype=np.float64)
        r = np.eye(3).reshape(-1)
        d = np.array(c.get("dist", [0] * 5), dtype=np.float64)
        roi = M["sensor_msgs/msg/RegionOfInterest"](x_offset=0, y_offset=0, height=0, width=0, do_rectify=False)
        kw = dict(header=header(t, frame), height=int(c["height"]), width=int(c["width"]),
                  distortion_model="plumb_bob", binning_x=0, binning_y=0, roi=roi)
        kw.update(dict(D=d, K=k, R=r, P=p) if ros1 else dict(d=d, k=k, r=r, p=p))
        return M["sensor_msgs/msg/CameraInfo"](**kw)

    def read_png(path):
        px = np.array(PilImage.open(path))
        if px.ndim != 2:
            raise BagError("%s: expected a single-channel PNG" % path)
        return px.astype(np.uint16)

    def class_code(name):
        return {"trunk": 1, "pole": 2, "post": 2}.get(name.strip())

    lines = (ds / "data.csv").read_text().splitlines()
    col = {n.strip(): i for i, n in enumerate(lines[0].split(","))}
    conns = {}

    def conn(topic, ty):
        if topic not in conns:
            conns[topic] = writer.add_connection(topic, ty, typestore=ts)
        return conns[topic]

    omit = set(a.omit.split(",")) if a.omit else set()

    def put(topic, ty, t, msg):
        if topic.strip("/").split("/")[0] not in omit:
            writer.write(conn(topic, ty), t, ser(msg, ty))

    gps_offset = [float(v) for v in a.gps_offset.split(",")] if a.gps_offset else None
    gps_fixes = read_gps_fixes(a.gps_fixes) if a.gps_fixes else None

    cov = np.zeros(36, dtype=np.float64)
    writer.open()
    try:
        for k, line in enumerate(lines[1:]):
            if not line.strip():
                continue
            f = line.split(",")
            g = lambda name, default="": f[col[name]].strip() if name in col and f[col[name]].strip() else default
            index = int(g("index"))
            # Exact decimal nanoseconds (a double of ~1e18 ns would round to 128 ns).
            t = int(Decimal(g("timestamp")) * 10**9) if g("timestamp") else int(Decimal(1.0e9 + index / a.rate) * 10**9)
            if k == 0:
                tfs = [transform(t, "base_link", "laser", pose6_to_tf(lidar_pose))]
                if cam is not None:
                    mount = pose6_to_tf(cam.get("sensor_pose", [0.0] * 6)) @ OPTICAL_IN_BODY
                    tfs.append(transform(t, "base_link", "camera_depth_optical_frame", mount))
                    c2d = pose6_to_tf(cam.get("color_from_depth", [0.0] * 6))
                    tfs.append(transform(t, "camera_depth_optical_frame", "camera_color_optical_frame",
                                         np.linalg.inv(OPTICAL_IN_BODY) @ c2d @ OPTICAL_IN_BODY))
                put("/tf_static", TF, t, M[TF](transforms=tfs))
            head, beams = read_lidar_csv(ds / g("lidar_csv"))
            rng = np.array([b[0] for b in beams], dtype=np.float32)
            inten = np.array([b[1] for b in beams], dtype=np.float32) if beams and all(b[1] is not None for b in beams) \
                else np.zeros(0, dtype=np.float32)
            put("/scan", LASER, t, M[LASER](
                header=header(t, "laser", k), angle_min=head["angle_min_rad"], angle_max=head["angle_max_rad"],
                angle_increment=head["angle_increment_rad"], time_increment=head.get("time_increment_s", 0.0),
                scan_time=head.get("scan_time_s", 0.0), range_min=head["range_min_m"], range_max=head["range_max_m"],
                ranges=rng, intensities=inten))
            pose = M["geometry_msgs/msg/Pose"](
                position=M["geometry_msgs/msg/Point"](x=float(g("odom_pos_x")), y=float(g("odom_pos_y")),
                                                      z=float(g("odom_pos_z", "0"))),
                orientation=M["geometry_msgs/msg/Quaternion"](
                    x=float(g("odom_orient_x")), y=float(g("odom_orient_y")), z=float(g("odom_orient_z")),
                    w=float(g("odom_orient_w"))))
            zero = M["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0)
            put("/odom", ODOM, t, M[ODOM](
                header=header(t, "odom", k), child_frame_id="base_link",
                pose=M["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=cov),
                twist=M["geometry_msgs/msg/TwistWithCovariance"](
                    twist=M["geometry_msgs/msg/Twist"](linear=zero, angular=zero), covariance=cov)))
            fcov = np.zeros(9, dtype=np.float64)
            fcov[0] = fcov[4] = a.rtk_sigma ** 2
            fcov[8] = (2 * a.rtk_sigma) ** 2
            put("/gps/filtered", FIX, t, M[FIX](
                header=header(t, "gps", k), status=M["sensor_msgs/msg/NavSatStatus"](status=GBAS_FIX, service=1),
                latitude=float(g("latitude")), longitude=float(g("longitude")), altitude=float(g("altitude", "0")),
                position_covariance=fcov, position_covariance_type=2))
            if gps_fixes is not None and t in gps_fixes:  # a second receiver (frames without a fix: none)
                lat, lon, alt, sigma = gps_fixes[t]
                gcov = np.zeros(9, dtype=np.float64)
                gcov[0] = gcov[4] = sigma * sigma  # read back as sqrt((c00 + c11) / 2): sigma exactly
                gcov[8] = (2 * sigma) ** 2
                put("/fix", FIX, t, M[FIX](
                    header=header(t, "gps", k), status=M["sensor_msgs/msg/NavSatStatus"](status=0, service=1),
                    latitude=lat, longitude=lon, altitude=alt, position_covariance=gcov, position_covariance_type=2))
            if gps_offset:  # a second, non-RTK receiver: the RTK position + a constant offset (E, N) [m]
                lat, r = float(g("latitude")), 6378137.0
                gcov = np.zeros(9, dtype=np.float64)
                gcov[0] = gcov[4] = a.gps_sigma ** 2
                gcov[8] = (2 * a.gps_sigma) ** 2
                put("/fix", FIX, t, M[FIX](
                    header=header(t, "gps", k), status=M["sensor_msgs/msg/NavSatStatus"](status=0, service=1),
                    latitude=lat + math.degrees(gps_offset[1] / r),
                    longitude=float(g("longitude")) + math.degrees(gps_offset[0] / (r * math.cos(math.radians(lat)))),
                    altitude=float(g("altitude", "0")), position_covariance=gcov, position_covariance_type=2))
            depth = g("depth_image")
            if depth and (ds / depth).exists() and "camera" not in omit:
                if cam is None:
                    raise BagError("the dataset has depth images: give its camera YAML with --camera")
                put("/camera/depth/camera_info", INFO, t, info(t, "camera_depth_optical_frame", cam["depth"]))
                if "color" in cam:
                    put("/camera/color/camera_info", INFO, t, info(t, "camera_color_optical_frame", cam["color"]))
                put("/camera/depth/image_rect_raw", IMAGE, t,
                    image(t, "camera_depth_optical_frame", read_png(ds / depth).astype("<u2"), "16UC1"))
                rgb = g("rgb_image")
                if rgb and (ds / rgb).exists():  # the colour PNG as it is: a CompressedImage
                    put("/camera/color/image_raw/compressed", COMPRESSED, t, M[COMPRESSED](
                        header=header(t, "camera_color_optical_frame"), format="bgr8; png compressed bgr8",
                        data=np.frombuffer((ds / rgb).read_bytes(), dtype=np.uint8)))
                mask = g("mask_image")
                if mask and (ds / mask).exists():
                    ids = read_png(ds / mask).astype(np.uint32)
                    side = (ds / mask).with_suffix(".csv")
                    if side.exists():  # classes travel in the ids: 1000 * class code + id
                        table = {}
                        for row in side.read_text().splitlines()[1:]:
                            i, c = row.split(",")[:2]
                            table[int(i)] = class_code(c)
                        recoded = np.zeros_like(ids)
                        for i, c in table.items():
                            if c is not None and i < 1000:
                                recoded[ids == i] = 1000 * c + i
                        ids = recoded
                    put("/camera/instance_mask", IMAGE, t,
                        image(t, "camera_depth_optical_frame", ids.astype("<u2"), "mono16"))
    finally:
        writer.close()
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    t = sub.add_parser("to-dataset")
    t.add_argument("bag")
    t.add_argument("out")
    for name in ("lidar", "odom", "rtk", "gps", "depth", "color", "mask", "depth-info", "color-info"):
        t.add_argument("--%s-topic" % name, dest="%s_topic" % name.replace("-", "_"))
    t.add_argument("--base-frame", default=None)
    t.add_argument("--max-age", type=float, default=1.0, help="oldest odometry/fix a scan takes [s]")
    t.add_argument("--camera-max-dt", type=float, default=0.05, help="image-to-scan time tolerance [s]")
    f = sub.add_parser("from-dataset")
    f.add_argument("dataset")
    f.add_argument("bag")
    f.add_argument("--format", choices=["ros1", "ros2", "ros2-mcap"], required=True)
    f.add_argument("--lidar-pose", default=None)
    f.add_argument("--camera", default=None)
    f.add_argument("--rate", type=float, default=3.4, help="frame rate for data.csv without timestamps [Hz]")
    f.add_argument("--rtk-sigma", type=float, default=0.02, help="1-sigma the RTK fixes state [m]")
    f.add_argument("--gps-offset", default=None, help="also write /fix: a GPS at the RTK position + E,N [m]")
    f.add_argument("--gps-fixes", default=None, help="also write /fix: the fixes of this file (the dataset's "
                                                     "noisy_gps.csv: the simulator's GPS, as the filter got it)")
    f.add_argument("--gps-sigma", type=float, default=1.5, help="1-sigma the --gps-offset fixes state [m]")
    f.add_argument("--omit", default=None, help="topics not to write: comma-separated first name parts "
                                                "(scan, odom, gps, camera, tf_static)")
    a = ap.parse_args(argv)
    try:
        return to_dataset(a) if a.cmd == "to-dataset" else from_dataset(a)
    except BagError as e:
        print("error: %s" % e, file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
