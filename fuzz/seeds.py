#!/usr/bin/env python3
"""Seeds for the harnesses that fuzz_make_seeds does not write: samples of ../shared/data cut to the
harness's -max_len (byte 0 = the harness's selector where it has one) and small files of the formats
pgff has no writer for here (sqlite bag, PLY, PCD, NCLT hits, sim folder, calib). Writes into
CORPUS/<harness>/ only (a build folder, never the repository).

usage: seeds.py SHARED_DATA CORPUS REPO_ROOT
"""
import pathlib
import sqlite3
import struct
import sys


def save(corpus, harness, name, data):
    path = corpus / harness / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)


def head(path, limit):
    with open(path, "rb") as f:
        return f.read(limit)


def shared_samples(data, corpus):
    """(harness, file, selector byte or None, bytes kept)."""
    samples = [
        ("rosbag1", "bags/ros1_ouster/512x10_raw.bag", None, 65536),
        ("velodyne_calibration", "pcap/velodyne/HDL-32.xml", 0, 65536),
        ("velodyne_calibration", "pcap/velodyne/VLP-16.xml", 0, 65536),
        ("velodyne_calibration", "bags/ros2_velodyne/calibration/VLP16.yaml", 1, 65536),
        ("velodyne_calibration", "bags/ros2_velodyne/calibration/VLP32.yaml", 1, 65536),
        ("kitti_bin", "scans/kitti00_94_95/000094.bin", None, 4096),
        ("nclt", "scans/nclt_velodyne_sync/1326652795280148.bin", 0, 4096),
        ("kitti_text", "trajectories/evo/KITTI_00_gt_times.txt", 0, 2048),
        ("trajectory", "trajectories/evo/freiburg1_xyz-groundtruth.txt", 0, 4096),
        ("trajectory", "trajectories/kitti_gt/00.txt", 1, 4096),
        ("cloud_file", "bags/ros2_velodyne/nebula_velodyne_vlp16/1673400472138016708.pcd", 0, 16384),
    ]
    for pcap in sorted((data / "pcap").rglob("*.pcap")):
        samples.append(("pcap", str(pcap.relative_to(data)), None, 65536))
    for meta in sorted((data / "pcap/ouster").glob("*.json")):
        samples.append(("ouster_metadata", str(meta.relative_to(data)), None, 65536))
    for db3 in sorted((data / "bags").rglob("*.db3")):
        samples.append(("ros2_sqlite", str(db3.relative_to(data)), None, 1 << 20))
    for harness, rel, selector, limit in samples:
        path = data / rel
        if not path.exists():
            continue
        prefix = b"" if selector is None else bytes([selector])
        save(corpus, harness, path.name, prefix + head(path, limit - len(prefix)))


def sqlite_seed(corpus, cdr_imu):
    path = corpus / "ros2_sqlite" / "small.db3"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.unlink(missing_ok=True)
    db = sqlite3.connect(path)
    db.executescript(
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
        " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
        "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,"
        " timestamp INTEGER NOT NULL, data BLOB NOT NULL);")
    db.execute("INSERT INTO topics VALUES (1, '/imu', 'sensor_msgs/msg/Imu', 'cdr', '')")
    for i in range(3):
        db.execute("INSERT INTO messages VALUES (?, 1, ?, ?)", (i + 1, 1000000000 + i * 10000000, cdr_imu))
    db.commit()
    db.execute("VACUUM")
    db.close()


def ply_seeds(corpus):
    header = ("ply\nformat {}\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
              "property float intensity\nproperty uchar ring\nend_header\n")
    rows = [(1.0, 2.0, 3.0, 10.0, 1), (4.0, 5.0, 6.0, 20.0, 2), (-1.0, 0.5, 0.25, 30.0, 3)]
    ascii_body = "".join(f"{x} {y} {z} {i} {r}\n" for x, y, z, i, r in rows)
    binary_body = b"".join(struct.pack("<ffffB", *row) for row in rows)
    save(corpus, "ply", "ascii.ply", (header.format("ascii 1.0") + ascii_body).encode())
    save(corpus, "ply", "binary.ply", header.format("binary_little_endian 1.0").encode() + binary_body)
    save(corpus, "cloud_file", "binary.ply", b"\x01" + header.format("binary_little_endian 1.0").encode()
         + binary_body)
    pcd = ("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity t\nSIZE 4 4 4 4 4\nTYPE F F F F F\n"
           "COUNT 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA {}\n")
    save(corpus, "cloud_file", "ascii.pcd", b"\x00" + (pcd.format("ascii") + "".join(
        f"{x} {y} {z} {i} {0.01 * r}\n" for x, y, z, i, r in rows)).encode())
    save(corpus, "cloud_file", "binary.pcd", b"\x00" + pcd.format("binary").encode() + b"".join(
        struct.pack("<fffff", x, y, z, i, 0.01 * r) for x, y, z, i, r in rows))
    # binary_compressed: the fields one after the other (60 bytes), LZF-coded as two literal runs of 32 and
    # 28 bytes (the fuzzer mutates control bytes into back references).
    columns = b"".join(struct.pack("<3f", *(row[k] for row in rows)) for k in range(4)) + struct.pack(
        "<3f", *(0.01 * r for *_, r in rows))
    lzf = bytes([len(columns[:32]) - 1]) + columns[:32] + bytes([len(columns[32:]) - 1]) + columns[32:]
    save(corpus, "cloud_file", "compressed.pcd", b"\x00" + pcd.format("binary_compressed").encode()
         + struct.pack("<II", len(lzf), len(columns)) + lzf)
    save(corpus, "cloud_file", "big_endian.ply", b"\x01" + header.format("binary_big_endian 1.0").encode()
         + b"".join(struct.pack(">ffffB", *row) for row in rows))
    save(corpus, "cloud_file", "ascii.ply", b"\x01" + (header.format("ascii 1.0") + ascii_body).encode())


def nclt_hits_seed(corpus):
    out = b""
    for packet in range(3):
        hits = [(20000 + 100 * k, 20000, 20000 + 10 * k, 50, k) for k in range(4)]
        out += struct.pack("<4HIQ4x", 44444, 44444, 44444, 44444, len(hits), 1326652795280148 + packet * 1000)
        out += b"".join(struct.pack("<3HBB", *h) for h in hits)
    save(corpus, "nclt", "hits.bin", b"\x01" + out)


def prefixed(part):
    return struct.pack("<H", len(part)) + part


def sim_seed(corpus):
    manifest = (b'{"format": "pgff-sim", "version": 1, "num_frames": 1, "lidar_model": "vlp16",'
                b' "T_imu_lidar": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}')
    frames = b"index,start_stamp_ns,end_stamp_ns,num_points\n0,1000000000,1100000000,2\n"
    scan = struct.pack("<5fHH", 1, 2, 3, 10, 0.01, 3, 0) + struct.pack("<5fHH", 4, 5, 6, 20, 0.02, 4, 1)
    imu = (b"stamp_ns,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z\n"
           b"1000000000,0,0,0,0,0,9.81\n1050000000,0,0,0.1,0,0,9.81\n")
    save(corpus, "sim_folder", "one_frame", prefixed(manifest) + prefixed(frames) + prefixed(scan) + imu)


def text_seeds(corpus, repo):
    tr = " ".join(["1", "0", "0", "0.1", "0", "1", "0", "0.2", "0", "0", "1", "0.3"])
    save(corpus, "kitti_text", "calib.txt", b"\x01" + f"P0: {tr}\nTr: {tr}\n".encode())
    save(corpus, "kitti_text", "matrix4.txt", b"\x02" + f"{tr}\n0 0 0 1\n".encode())
    for yaml in sorted(repo.glob("examples/config/*.yaml")) + sorted(repo.glob("src/app/presets/*.yaml")):
        save(corpus, "config", yaml.name, yaml.read_bytes()[:65536])


def main():
    data, corpus, repo = (pathlib.Path(p) for p in sys.argv[1:4])
    if data.is_dir():
        shared_samples(data, corpus)
    imu_seed = corpus / "cdr_msgs" / "imu"
    if imu_seed.exists():
        sqlite_seed(corpus, imu_seed.read_bytes()[1:])
    ply_seeds(corpus)
    nclt_hits_seed(corpus)
    sim_seed(corpus)
    text_seeds(corpus, repo)


if __name__ == "__main__":
    main()
