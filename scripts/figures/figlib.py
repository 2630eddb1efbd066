"""Shared helpers for granflow's figure scripts (Debian python3-matplotlib + numpy)."""
import os
import sys

# Exit status that tells granflow the interpreter lacks matplotlib or numpy (it then warns once
# and draws no further figures); every figure script imports figlib before anything else.
MISSING_LIBRARIES = 3
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: E402
    import numpy as np  # noqa: E402
except ImportError as e:
    sys.stderr.write(f"granflow figures: {e}\n")
    sys.exit(MISSING_LIBRARIES)


def read_csv(path):
    """A granflow CSV ('#' comments, header line) as a dict of numpy columns."""
    with open(path) as f:
        lines = [l for l in f if l.strip() and not l.startswith("#")]
    header = [h.strip() for h in lines[0].split(",")]
    rows = [[float(x) for x in l.split(",")] for l in lines[1:]]
    data = np.array(rows, dtype=float).reshape(len(rows), len(header))
    return {h: data[:, i] for i, h in enumerate(header)}


def save(fig, path):
    """Write a PNG atomically: temporary name, then rename."""
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".tmp.png")
    fig.savefig(tmp, dpi=130, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)


def draw_parallel(*jobs):
    """Draws independent figures at once: each job (a function of no arguments that makes and
    saves its figures) but the last in a forked process, the last in this one; matplotlib is
    imported once, before the fork. Exits with status 1 if any job failed (its traceback is on
    stderr). Where fork is missing, the jobs run one after another."""
    if not hasattr(os, "fork") or len(jobs) < 2:
        for job in jobs:
            job()
        return
    children = []
    for job in jobs[:-1]:
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:  # the child draws its figure and leaves without running the parent's code
            status = 0
            try:
                job()
            except BaseException:  # noqa: BLE001 - reported, then the exit status says it
                import traceback

                traceback.print_exc()
                status = 1
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(status)
        children.append(pid)
    failed = False
    try:
        jobs[-1]()
    finally:
        for pid in children:
            _, status = os.waitpid(pid, 0)
            failed = failed or status != 0
    if failed:
        sys.exit(1)


def readable_log(ax, which="xy"):
    """Log axes labelled in plain numbers (a short log axis otherwise shows mixed 10^k and 7x10^-2
    labels, or a single one); call after plotting."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter, NullLocator

    import math

    fmt = FuncFormatter(lambda v, _: f"{v:g}")
    for name in which:
        axis = ax.xaxis if name == "x" else ax.yaxis
        lo, hi = ax.get_xlim() if name == "x" else ax.get_ylim()
        decades = math.log10(hi / lo) if lo > 0 and hi > lo else 1.0
        # As many labels per decade as fit: 1-2-5 over a short axis, one per decade over a long one.
        subs = (1.0, 2.0, 5.0) if decades <= 1.6 else (1.0, 3.0) if decades <= 3.2 else (1.0,)
        axis.set_major_locator(LogLocator(base=10, subs=subs))
        axis.set_major_formatter(fmt)
        axis.set_minor_locator(NullLocator())
        axis.set_minor_formatter(NullFormatter())


def thickness_unit(hmax):
    """(scale, unit) for plotting thicknesses given in m: mm for laboratory flows (below 0.1 m),
    m for field-scale ones."""
    return (1e3, "mm") if hmax < 0.1 else (1.0, "m")


def hstop(theta, t1, t2, a):
    """Eq. 1: h_stop/d = A (tan theta2 - tan theta) / (tan theta - tan theta1), angles in deg."""
    t = np.tan(np.radians(theta))
    return a * (np.tan(np.radians(t2)) - t) / (t - np.tan(np.radians(t1)))


def theta_stop(h, t1, t2, a):
    """Eq. 1 solved for theta (deg) at a layer thickness h (d)."""
    r1, r2 = np.tan(np.radians(t1)), np.tan(np.radians(t2))
    return np.degrees(np.arctan((a * r2 + h * r1) / (a + h)))


def ar_colors(ars):
    cmap = plt.get_cmap("viridis")
    lo, hi = min(ars), max(ars)
    return {a: cmap(0.0 if hi == lo else (a - lo) / (hi - lo) * 0.9) for a in ars}


def crop_limits(mask, x, y, pad):
    """x and y limits around the True cells of a (ny, nx) mask, `pad` cells wider (clamped to the
    grid); the whole grid if no cell is True."""
    if not mask.any():
        return (x[0], x[-1]), (y[0], y[-1])
    jj, ii = np.nonzero(mask)
    return ((x[max(ii.min() - pad, 0)], x[min(ii.max() + pad, len(x) - 1)]),
            (y[max(jj.min() - pad, 0)], y[min(jj.max() + pad, len(y) - 1)]))


def hillshade(z, dx, azimuth=315.0, altitude=45.0):
    """Lambert shading of a bed z (rows from the south) lit from the north-west."""
    gy, gx = np.gradient(z, dx)
    slope = np.arctan(np.hypot(gx, gy))
    aspect = np.arctan2(-gx, gy)
    az, alt = np.radians(360.0 - azimuth + 90.0), np.radians(altitude)
    shade = np.sin(alt) * np.cos(slope) + np.cos(alt) * np.sin(slope) * np.cos(az - aspect)
    return np.clip(shade, 0, 1)


def _chute_section(attrs):
    """The [chute] table of the resolved scene a DEM file records (root attribute `scene`)."""
    import tomllib

    scene = attrs.get("scene", "")
    scene = scene.decode() if isinstance(scene, bytes) else str(scene)
    try:
        return tomllib.loads(scene).get("chute", {})
    except tomllib.TOMLDecodeError:
        return {}


def chute_value(attrs, key):
    """A [chute] key of the recorded scene as a float, or None."""
    v = _chute_section(attrs).get(key)
    return float(v) if v is not None else None


def chute_title(attrs):
    """'AR 1.5, θ = 26°, H = 20.1 d' from a DEM file's root attributes: the resolved scene's
    [chute] ar and theta_deg, and the settled thickness (attribute H_d or settled_H_d)."""
    chute = _chute_section(attrs)
    parts = []
    if "ar" in chute:
        parts.append(f"AR {chute['ar']:g}")
    if "theta_deg" in chute:
        parts.append(rf"$\theta$ = {chute['theta_deg']:g}°")
    h = attrs.get("H_d", attrs.get("settled_H_d"))
    if h is not None:
        parts.append(f"H = {float(h):.1f} d")
    return ", ".join(parts)


# How a steady run ended, in words (steady.h5's status attribute).
STEADY_STATUS = {"steady": "steady", "not_steady": "not steady by max_tau", "stopped": "the flow stopped"}
