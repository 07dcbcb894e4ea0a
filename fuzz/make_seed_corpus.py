#!/usr/bin/env python3
"""Writes the seed corpora of fuzz/corpus/ (pcd, frame_dir, recognizer) that the fuzzers of this
folder start from; the loaders' fuzzers start from the repository's worlds/ and scenarios/.
The inputs' layouts are described at the top of each fuzzer's source. Run from anywhere:
    python3 fuzz/make_seed_corpus.py
Deterministic: the same files every time."""
import json
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
NAN = struct.pack('<f', float('nan'))


def write(kind, name, data):
    folder = os.path.join(HERE, 'corpus', kind)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), 'wb') as f:
        f.write(data)


def ray_box(origin, d, lo, hi):
    """Entry distance of a ray into an axis-aligned box, or None."""
    t0, t1 = 0.0, float('inf')
    for k in range(3):
        if abs(d[k]) < 1e-12:
            if origin[k] < lo[k] or origin[k] > hi[k]:
                return None
            continue
        a, b = (lo[k] - origin[k]) / d[k], (hi[k] - origin[k]) / d[k]
        t0, t1 = max(t0, min(a, b)), min(t1, max(a, b))
    return t0 if t0 <= t1 and t0 > 0 else None


def table_scene(width, height, f, camera_height, tilt_deg):
    """Depth [mm] and RGB of a camera at (0, 0, camera_height) looking along +y, tilted down:
    a 0.6 m table 0.73 m high, a box and a cup-sized block on it, the floor."""
    t = math.radians(tilt_deg)
    x_c, z_c = (1.0, 0.0, 0.0), (0.0, math.cos(t), -math.sin(t))
    y_c = (0.0, -math.sin(t), -math.cos(t))
    boxes = [((-0.3, 0.5, 0.0), (0.3, 1.1, 0.73), (150, 110, 80)),     # table
             ((-0.12, 0.7, 0.73), (-0.02, 0.76, 0.93), (200, 40, 30)),  # box
             ((0.05, 0.8, 0.73), (0.12, 0.87, 0.83), (230, 210, 40))]   # block
    origin = (0.0, 0.0, camera_height)
    depth, rgb = [], []
    for v in range(height):
        for u in range(width):
            dc = ((u - (width - 1) / 2) / f, (v - (height - 1) / 2) / f, 1.0)
            d = tuple(dc[0] * x_c[k] + dc[1] * y_c[k] + dc[2] * z_c[k] for k in range(3))
            best, colour = None, (120, 120, 120)
            for lo, hi, c in boxes:
                hit = ray_box(origin, d, lo, hi)
                if hit is not None and (best is None or hit < best):
                    best, colour = hit, c
            if best is None and d[2] < 0:
                best = -camera_height / d[2]  # the floor
            z = best * 1.0 if best is not None else None  # along the ray; z_C = t since dc.z = 1
            depth.append(0 if z is None or z > 4.0 else int(round(z * 1000)))
            rgb.extend(colour)
    return depth, rgb


def recognizer_input(width, height, f, pose_known, camera_height, tilt_deg, codes, rgb):
    head = struct.pack('<BBHBBB', width - 1, height - 1, int(round((f - 10) / 0.01)),
                       1 if pose_known else 0, int(round(camera_height * 100)), tilt_deg)
    return head + struct.pack('<%dH' % len(codes), *codes) + bytes(rgb)


def recognizer_seeds():
    w, h = 96, 72
    f = 525.0 * w / 640
    depth, rgb = table_scene(w, h, f, 1.2, 40)
    # 0 mm is "no reading": the fuzzer's code 0 (NaN).
    write('recognizer', 'table_with_pose', recognizer_input(w, h, f, True, 1.2, 40, depth, rgb))
    write('recognizer', 'table_without_pose',
          recognizer_input(w, h, f, False, 1.2, 40, depth, rgb))
    write('recognizer', 'no_reading', recognizer_input(8, 6, 10.0, True, 1.0, 30, [0] * 48,
                                                      [0] * 144))
    extremes = [k % 7 for k in range(48)]
    write('recognizer', 'extremes', recognizer_input(8, 6, 50.0, True, 1.0, 30, extremes,
                                                    [255] * 144))


def frame_entry(name_index, image, payload):
    return struct.pack('<BBI', name_index, 1 if image else 0, len(payload)) + payload


def image_spec(width, height, type_index, pixels):
    return struct.pack('<BBB', width, height, type_index) + pixels


def frame_dir_seeds():
    w, h = 32, 24
    f = 525.0 * w / 640
    depth, rgb = table_scene(w, h, f, 1.2, 40)
    identity = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    intrinsics = {'fx': f, 'fy': f, 'cx': (w - 1) / 2, 'cy': (h - 1) / 2, 'width': w, 'height': h}
    frame_json = dict(intrinsics, X_WC=identity, X_WD=identity, rgb_time_s=0.5,
                      depth_time_s=0.5, depth_intrinsics=intrinsics, metadata={'seed': 1})
    bgr = []
    for k in range(0, len(rgb), 3):
        bgr.extend((rgb[k + 2], rgb[k + 1], rgb[k]))
    depth16 = struct.pack('<%dH' % len(depth), *depth)
    disparity = struct.pack('<%dH' % len(depth),
                            *[2047 if z == 0 else int(1090 - 8 * 580 * 0.075 / (z / 1000))
                              for z in depth])
    labels = struct.pack('<%dH' % len(depth), *[1 if z and z < 1400 else 0 for z in depth])
    entries = [frame_entry(0, False, json.dumps(frame_json).encode()),
               frame_entry(1, True, image_spec(w, h, 1, bytes(bgr))),
               frame_entry(2, True, image_spec(w, h, 2, depth16)),
               frame_entry(3, True, image_spec(w, h, 2, disparity)),
               frame_entry(4, True, image_spec(w, h, 2, depth16)),
               frame_entry(5, True, image_spec(w, h, 2, labels))]
    write('frame_dir', 'whole', b''.join(entries))
    write('frame_dir', 'rgb_and_depth', b''.join(entries[:3]))
    old = dict(intrinsics, X_WC=identity, timestamp_s=2.0)
    write('frame_dir', 'one_timestamp',
          b''.join([frame_entry(0, False, json.dumps(old).encode())] + entries[1:3]))


def pcd_header(fields, sizes, types, width, height, data):
    return ('# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS %s\nSIZE %s\n'
            'TYPE %s\nCOUNT %s\nWIDTH %d\nHEIGHT %d\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\n'
            'DATA %s\n' % (' '.join(fields), ' '.join(map(str, sizes)), ' '.join(types),
                           ' '.join(['1'] * len(fields)), width, height, width * height,
                           data)).encode()


def lzf_repeat(pattern, total):
    """LZF (liblzf, as PCL's binary_compressed holds it) of `pattern` repeated to `total` bytes:
    one literal run, then back references at distance len(pattern) of up to 264 bytes."""
    out = bytearray([len(pattern) - 1]) + pattern
    left = total - len(pattern)
    distance = len(pattern) - 1
    while left > 0:
        n = min(left, 264)
        if n < 3:  # too short for a reference: a literal
            out += bytes([n - 1]) + (pattern * 3)[(total - left) % len(pattern):][:n]
        elif n - 2 < 7:
            out += bytes([(n - 2) << 5 | distance >> 8, distance & 0xff])
        else:
            out += bytes([7 << 5 | distance >> 8, n - 2 - 7, distance & 0xff])
        left -= n
    return bytes(out)


def pcd_seeds():
    # ascii, 4 x 2: organized but not 640 x 480 (rejected by size).
    points = '\n'.join('%g %g %g %d' % (0.1 * k, 0.0, 1.0, 0x808080) for k in range(8))
    write('pcd', 'ascii_small.pcd',
          pcd_header(['x', 'y', 'z', 'rgb'], [4, 4, 4, 4], ['F', 'F', 'F', 'U'], 4, 2, 'ascii') +
          points.encode() + b'\n')
    # binary, 640 x 480 header with the data of 8 points: a lying header.
    body = b''.join(struct.pack('<fffI', 0.1 * k, 0.0, 1.0, 0x808080) for k in range(8))
    write('pcd', 'binary_lying.pcd',
          pcd_header(['x', 'y', 'z', 'rgb'], [4, 4, 4, 4], ['F', 'F', 'F', 'U'], 640, 480,
                     'binary') + body)
    # binary_compressed, 640 x 480, every point without a reading, grey, with a label field:
    # fields one after another (x..., y..., z..., rgb..., label...), LZF-compressed.
    n = 640 * 480
    raw = b''
    compressed = bytearray()
    for pattern in (NAN, NAN, NAN, struct.pack('<I', 0x808080), struct.pack('<I', 0)):
        compressed += lzf_repeat(pattern, 4 * n)
    raw_size = 5 * 4 * n
    write('pcd', 'compressed_vga_with_label.pcd',
          pcd_header(['x', 'y', 'z', 'rgb', 'label'], [4] * 5, ['F', 'F', 'F', 'U', 'U'], 640,
                     480, 'binary_compressed') +
          struct.pack('<II', len(compressed), raw_size) + bytes(compressed))


if __name__ == '__main__':
    recognizer_seeds()
    frame_dir_seeds()
    pcd_seeds()
