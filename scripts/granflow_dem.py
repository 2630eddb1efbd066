"""Load a `granflow dem` run into numpy arrays (Debian python3-h5py + python3-numpy).

    import sys; sys.path.insert(0, "scripts")
    import granflow_dem
    run = granflow_dem.load("out/dem/dem.h5")
    run["position"].shape   # (snapshots, particles, 3), in d
    run["time_series"]["u"] # mean velocity along x, sqrt(g d)
    run.get("axis")         # rods: unit rod axes (snapshots, particles, 3)

Layout: docs/dem-output.md.
"""
import sys

import h5py
import numpy as np

FIELDS = ("position", "velocity", "omega")
# Rods: each sphere's body quaternion (w, x, y, z), (snapshots, particles, 4), and its unit rod
# axis in space, (snapshots, particles, 3).
ROD_FIELDS = ("orientation", "axis")


def load(path):
    """Every snapshot field, the static per-particle arrays, the time series and the run record."""
    out = {}
    with h5py.File(path, "r") as f:
        part = f["/particles/all"]
        for name in FIELDS:
            out[name] = np.asarray(part[name]["value"])
        for name in ROD_FIELDS:  # rods only
            if name in part:
                out[name] = np.asarray(part[name]["value"])
        out["time"] = np.asarray(part["position"]["time"])
        out["step"] = np.asarray(part["position"]["step"]).astype(np.int64)
        out["radius"] = np.asarray(part["radius"])
        out["body"] = np.asarray(part["body"]).astype(np.int64)
        out["fixed"] = np.asarray(part["fixed"]) > 0.5
        out["box"] = np.asarray(part["box"]["edges"])
        out["time_series"] = {k: np.asarray(v) for k, v in f["/time_series"].items()}
        out["attributes"] = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
    return out


if __name__ == "__main__":
    run = load(sys.argv[1])
    print(f"{run['position'].shape[0]} snapshots of {run['position'].shape[1]} particles, "
          f"t = {run['time'][0]:.3g} .. {run['time'][-1]:.3g} tau; code {run['attributes'].get('code_version')}")
