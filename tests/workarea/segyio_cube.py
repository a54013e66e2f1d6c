"""Writes segyio's cube of each SEG-Y file as raw little-endian float32, inline-major.

usage: segyio_cube.py IN.sgy OUT.raw ENDIAN [IN.sgy OUT.raw ENDIAN ...]  (ENDIAN: big or little)

segyio.tools.cube returns (slow line, fast line, samples) in file order; a crossline-sorted
file is transposed so that every output is (inline, crossline, sample), samples fastest, the
lines in file order: the layout of a seisview work area. Prints one JSON line per file with
the shape, or the error segyio gave.
"""
import json
import sys

import numpy as np
import segyio


def main(argv):
    triples = list(zip(argv[1::3], argv[2::3], argv[3::3]))
    for source, target, endian in triples:
        try:
            with segyio.open(source, ignore_geometry=False, endian=endian) as f:
                if len(f.offsets) > 1:
                    print(json.dumps({"source": source, "prestack": True}))
                    continue
                cube = segyio.tools.cube(f)
                if f.sorting == segyio.TraceSortingFormat.CROSSLINE_SORTING:
                    cube = cube.transpose(1, 0, 2)
            np.ascontiguousarray(cube, dtype="<f4").tofile(target)
            print(json.dumps({"source": source, "shape": list(cube.shape)}))
        except Exception as error:  # segyio's own refusal is an answer, not a failure
            print(json.dumps({"source": source, "error": str(error)}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
