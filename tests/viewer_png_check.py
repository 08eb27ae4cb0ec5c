#!/usr/bin/env python3
"""Checks two ngrid-view screenshots (frame 1 and a later frame) without numpy:
each shows particles (a good share of pixels differs from the background,
which is the most common color, and is colored: the box wire frame is gray,
the particles' color ramp is not) and the two images differ.

usage: viewer_png_check.py FIRST.png LATER.png [min_foreground_share] [min_changed_share]
(defaults 0.03 and 0.005; at least half the foreground share must be colored)
"""
import struct
import sys
import zlib


def read_png(path):
    """(width, height, rows) for an 8-bit, non-interlaced RGB or RGBA PNG;
    rows is a list of bytes objects, one pixel = 3 or 4 bytes."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG file")
    pos, idat, header = 8, [], None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    if header is None:
        raise ValueError(f"{path}: no IHDR chunk")
    width, height, depth, color, _, _, interlace = header
    if depth != 8 or color not in (2, 6) or interlace:
        raise ValueError(f"{path}: expected 8-bit RGB/RGBA, non-interlaced")
    bpp = 3 if color == 2 else 4
    raw = zlib.decompress(b"".join(idat))
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + ((a + b) >> 1)) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 255
            elif kind != 0:
                raise ValueError(f"{path}: bad filter type {kind}")
        rows.append(bytes(line))
        prev = line
    return width, height, bpp, rows


def pixels(image):
    width, height, bpp, rows = image
    for row in rows:
        for x in range(width):
            yield row[x * bpp:x * bpp + 3]


def differs(p, q, tolerance=12):
    return max(abs(p[0] - q[0]), abs(p[1] - q[1]), abs(p[2] - q[2])) > tolerance


def colored(p, chroma=48):
    return max(p) - min(p) >= chroma


def main(argv):
    if len(argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    min_foreground = float(argv[3]) if len(argv) > 3 else 0.03
    min_changed = float(argv[4]) if len(argv) > 4 else 0.005
    first, later = read_png(argv[1]), read_png(argv[2])
    if first[:2] != later[:2]:
        print(f"FAIL: sizes differ: {first[:2]} vs {later[:2]}")
        return 1
    total = first[0] * first[1]
    ok = True
    for name, image in ((argv[1], first), (argv[2], later)):
        counts = {}
        for p in pixels(image):
            counts[p] = counts.get(p, 0) + 1
        background = max(counts, key=counts.get)
        share = sum(n for p, n in counts.items() if differs(p, background)) / total
        share_colored = sum(n for p, n in counts.items()
                            if differs(p, background) and colored(p)) / total
        good = share >= min_foreground and share_colored >= min_foreground / 2
        print(f"{'ok' if good else 'FAIL'}: {name}: {share:.2%} of pixels differ from the "
              f"background {tuple(background)}, {share_colored:.2%} are also colored "
              f"(need {min_foreground:.2%} and {min_foreground / 2:.2%})")
        ok &= good
    changed = sum(1 for p, q in zip(pixels(first), pixels(later)) if differs(p, q)) / total
    verdict = "ok" if changed >= min_changed else "FAIL"
    print(f"{verdict}: {changed:.2%} of pixels changed between the two frames "
          f"(need {min_changed:.2%})")
    ok &= changed >= min_changed
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
