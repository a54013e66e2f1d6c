"""Prints what segyio reads from a SEG-Y file as one JSON object, for the tests of seis export.

usage: segyio_read.py IN.sgy cube|line

cube: opened with its geometry (inline at byte 189, crossline at 193), as segyio reads a 3-D
survey: "ilines", "xlines", the cube's "shape". line: opened without geometry, as a 2-D line.
Both: "samples" (segyio's times, from the delay and the interval), "format", and per trace its
"il", "xl", "cdp_x", "cdp_y" (the scalar applied), "id" (trace identification code) and "data".
"""
import json
import sys

import segyio
from segyio import TraceField


def scaled(value, scalar):
    if scalar < 0:
        return value / -scalar
    if scalar > 0:
        return value * scalar
    return float(value)


def main(path, mode):
    with segyio.open(path, ignore_geometry=(mode == "line"), iline=189, xline=193) as f:
        report = {"samples": [float(t) for t in f.samples],
                  "format": int(f.bin[segyio.BinField.Format]),
                  "traces": []}
        if mode == "cube":
            report["ilines"] = [int(i) for i in f.ilines]
            report["xlines"] = [int(x) for x in f.xlines]
            report["shape"] = list(segyio.tools.cube(f).shape)
        for n in range(f.tracecount):
            h = f.header[n]
            scalar = h[TraceField.SourceGroupScalar]
            report["traces"].append({
                "il": h[TraceField.INLINE_3D],
                "xl": h[TraceField.CROSSLINE_3D],
                "cdp_x": scaled(h[TraceField.CDP_X], scalar),
                "cdp_y": scaled(h[TraceField.CDP_Y], scalar),
                "id": h[TraceField.TraceIdentificationCode],
                "data": [float(v) for v in f.trace[n]],
            })
    print(json.dumps(report))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
