"""Work-precision figure of `granflow bench shallow`."""
import csv
import os
import sys

from figlib import plt, read_csv, readable_log, save


def main(d):
    data = read_csv(os.path.join(d, "bench_shallow.csv"))
    with open(os.path.join(d, "bench_shallow_labels.csv")) as f:
        labels = list(csv.DictReader(f))
    fig, axes = plt.subplots(2, 2, figsize=(10, 8))
    for p, (name, ylabel) in enumerate([("dam break", "L1 error of h (m$^2$)"), ("release to rest", "runout error (m)")]):
        methods = sorted(set(l["method"] for l, pid in zip(labels, data["problem_id"]) if pid == p),
                         key=lambda m: [l["method"] for l in labels].index(m))
        for m in methods:
            idx = [i for i, l in enumerate(labels) if l["method"] == m and data["problem_id"][i] == p]
            err = [max(data["error"][i], 1e-12) for i in idx]
            for ax, x in ((axes[p][0], [data["wall_s"][i] for i in idx]), (axes[p][1], [data["rhs_evaluations"][i] for i in idx])):
                ax.loglog(x, err, "o-", label=m, ms=4)
        axes[p][0].set_xlabel("wall time (s)")
        axes[p][1].set_xlabel("right-hand-side evaluations")
        for ax in axes[p]:
            ax.set_ylabel(ylabel)
            ax.set_title(name)
            readable_log(ax)
        axes[p][0].legend(fontsize=6)
    fig.tight_layout()
    save(fig, os.path.join(d, "bench_shallow.png"))


if __name__ == "__main__":
    main(sys.argv[1])
