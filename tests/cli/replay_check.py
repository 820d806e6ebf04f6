#!/usr/bin/env python3
"""Checks what the replay page reported in <pre id="test-result"> (chromium --dump-dom of the page opened
with #test=T): no error on the page or the console, the expected panels, and -- given the FCD the same run
wrote and the screenshot -- that every vehicle of the FCD at that time is drawn where its position puts it,
and that the screenshot shows its colour there. Standard library only (PNG decoded with zlib)."""
import argparse
import html
import json
import re
import struct
import sys
import xml.etree.ElementTree as ET
import zlib

# Positions are quantised to 0.1 m (replay) and printed to 0.01 m (FCD): 0.05 + 0.005 m apart at most.
POS_TOL_M = 0.056
PIXEL_TOL = 0.5  # the page's canvas coordinates vs the transform applied to the FCD position, pixels
COLOUR_TOL = 40  # per channel: anti-aliasing at the body's middle pixel never shifts a colour this far
MIN_COLOUR_SHARE = 0.9  # of the vehicles in view (a stopped vehicle's outline may cover a tiny body)


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def read_result(path):
    text = open(path, encoding="utf-8").read()
    m = re.search(r'<pre id="test-result">(.*?)</pre>', text, re.S)
    if not m or not m.group(1).strip():
        fail("the page wrote no test result (did its script run?)")
    return json.loads(html.unescape(m.group(1)))


def read_fcd(path, time_s):
    for _, el in ET.iterparse(path):
        if el.tag == "timestep" and abs(float(el.get("time")) - time_s) < 1e-6:
            return {int(v.get("id")): (float(v.get("x")), float(v.get("y"))) for v in el.iter("vehicle")}
        if el.tag == "timestep":
            el.clear()
    fail("no FCD timestep at %g s" % time_s)


def read_png(path):
    """RGB(A) 8-bit non-interlaced PNG -> (width, height, channels, rows of bytes)."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail(path + " is not a PNG")
    pos, idat, w = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or ctype not in (2, 6) or interlace:
                fail("unexpected PNG format (depth %d, colour type %d)" % (depth, ctype))
            ch = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw, stride, rows, prev = zlib.decompress(idat), w * ch, [], bytearray(w * ch)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - ch] if i >= ch else 0
            b, c = prev[i], prev[i - ch] if i >= ch else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return w, h, ch, rows


def rgb(css):
    return tuple(int(css[i:i + 2], 16) for i in (1, 3, 5))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dom", required=True)
    ap.add_argument("--console", required=True)
    ap.add_argument("--panels", type=int, required=True)
    ap.add_argument("--labels", nargs="*")
    ap.add_argument("--fcd")
    ap.add_argument("--fcd-time", type=float)
    ap.add_argument("--png")
    a = ap.parse_args()

    # The player never writes to the console: any message there is an error or a warning.
    console = [l for l in open(a.console, encoding="utf-8", errors="replace") if ":CONSOLE" in l]
    if console:
        fail("the console shows: " + console[0].strip())
    r = read_result(a.dom)
    if r.get("errors"):
        fail("the page reported errors: %s" % r["errors"])
    if len(r["panels"]) != a.panels:
        fail("%d panels drawn, expected %d" % (len(r["panels"]), a.panels))
    if a.labels and [p["label"] for p in r["panels"]] != a.labels:
        fail("panel labels %s, expected %s" % ([p["label"] for p in r["panels"]], a.labels))
    for p in r["panels"]:
        if not p["vehicles"]:
            fail("panel '%s' drew no vehicle at t = %g s" % (p["label"], r["time"]))
    print("page: t = %g s, %s vehicles drawn, no error" % (r["time"], [len(p["vehicles"]) for p in r["panels"]]))
    if not a.fcd:
        return

    t = r["transform"]
    drawn = {v["id"]: v for v in r["panels"][0]["vehicles"]}
    fcd = read_fcd(a.fcd, a.fcd_time)
    if set(drawn) != set(fcd):
        fail("drawn vehicles differ from the FCD's: %d only drawn, %d only in the FCD"
             % (len(set(drawn) - set(fcd)), len(set(fcd) - set(drawn))))
    for vid, (x, y) in fcd.items():
        v = drawn[vid]
        if abs(v["x"] - x) > POS_TOL_M or abs(v["y"] - y) > POS_TOL_M:
            fail("vehicle %d is at (%.2f, %.2f) in the replay, (%.2f, %.2f) in the FCD" % (vid, v["x"], v["y"], x, y))
        cx, cy = t["ox"] + x * t["s"], t["oy"] - y * t["s"]
        if abs(v["cx"] - cx) > POS_TOL_M * t["s"] + PIXEL_TOL or abs(v["cy"] - cy) > POS_TOL_M * t["s"] + PIXEL_TOL:
            fail("vehicle %d drawn at (%.1f, %.1f), its position maps to (%.1f, %.1f)"
                 % (vid, v["cx"], v["cy"], cx, cy))
    print("positions: all %d vehicles of the FCD at %g s drawn where they are" % (len(fcd), a.fcd_time))
    if not a.png:
        return

    w, h, ch, rows = read_png(a.png)
    canvas = r["panels"][0]["canvas"]
    legend = [rgb(c) for _, c in r["legend"]]
    seen = matched = 0
    for v in drawn.values():
        px, py = int(canvas["left"] + v["mx"]), int(canvas["top"] + v["my"])
        in_canvas = 0 <= v["mx"] < canvas["width"] and 0 <= v["my"] < canvas["height"]
        if not in_canvas or not (0 <= px < w and 0 <= py < h):
            continue
        seen += 1
        pixel = tuple(rows[py][px * ch:px * ch + 3])
        if all(abs(pc - lc) <= COLOUR_TOL for pc, lc in zip(pixel, legend[v["tag"]])):
            matched += 1
    if seen < 20:
        fail("only %d vehicles in view of the screenshot" % seen)
    if matched < MIN_COLOUR_SHARE * seen:
        fail("the screenshot shows the vehicle's colour under only %d of %d vehicles in view" % (matched, seen))
    print("screenshot: %d of %d vehicles in view show their colour" % (matched, seen))


if __name__ == "__main__":
    main()
