"""Node-by-node comparison of a seis krige work area with gstat's arrays (bench/run_krige_bench.sh).

    python3 krige_compare.py WORKAREA GSTAT_PREFIX LABEL

Reads the work area's estimate (volume.vti at the manifest's volume.offset, float32, x fastest)
and, when GSTAT_PREFIX.var.f64 exists, its variance array, against gstat's raw float64 arrays in
the same node order. Prints one JSON object: per array, the largest absolute difference, the
range of gstat's values, their ratio, the node where it occurs and the NaN counts.
"""
import json
import os
import sys

import numpy as np


def read_array(workarea, entry, count):
    with open(os.path.join(workarea, entry["path"]), "rb") as f:
        f.seek(entry["offset"])
        data = np.frombuffer(f.read(4 * count), dtype="<f4")
    if data.size != count:
        sys.exit(f"krige_compare: {entry['path']} holds {data.size} values, not {count}")
    return data.astype(np.float64)


def compare(ours, theirs):
    both = np.isfinite(ours) & np.isfinite(theirs)
    diff = np.abs(ours - theirs)
    diff[~both] = 0.0
    worst = int(np.argmax(diff))
    value_range = float(np.nanmax(theirs) - np.nanmin(theirs))
    return {
        "max_abs_diff": float(diff[worst]),
        "range": value_range,
        "relative": float(diff[worst] / value_range) if value_range > 0 else float("nan"),
        "nodes_over_1e-4": int(np.count_nonzero(diff > 1e-4 * value_range)),
        "mean_abs_diff": float(diff[both].mean()) if both.any() else float("nan"),
        "worst_node": worst,
        "ours_at_worst": float(ours[worst]),
        "gstat_at_worst": float(theirs[worst]),
        "ours_nan": int(np.count_nonzero(~np.isfinite(ours))),
        "gstat_nan": int(np.count_nonzero(~np.isfinite(theirs))),
        "nan_mismatch": int(np.count_nonzero(np.isfinite(ours) != np.isfinite(theirs))),
    }


def main():
    workarea, prefix, label = sys.argv[1:4]
    manifest = json.load(open(os.path.join(workarea, "workarea.json")))
    shape = manifest["volume"]["shape"]
    count = int(np.prod(shape))
    result = {"label": label, "shape": shape}
    theirs = np.fromfile(prefix + ".pred.f64", dtype="<f8")
    if theirs.size != count:
        sys.exit(f"krige_compare: {prefix}.pred.f64 holds {theirs.size} values, not {count}")
    result["estimate"] = compare(read_array(workarea, manifest["volume"], count), theirs)
    if os.path.exists(prefix + ".var.f64"):
        variance = [a for a in manifest.get("arrays", []) if a["name"] == "variance"]
        if not variance:
            sys.exit("krige_compare: the work area has no variance array")
        theirs = np.fromfile(prefix + ".var.f64", dtype="<f8")
        result["variance"] = compare(read_array(workarea, variance[0], count), theirs)
    print(json.dumps(result))


if __name__ == "__main__":
    main()
