"""Figure of `granflow bench steady`: standard error of u against averaged simulated time and
against wall time, for the fast and paper presets, with the bias of fast against paper."""
import os
import sys

from figlib import plt, read_csv, readable_log, save


def main(d, cheap="fast", reference="paper"):
    t = read_csv(os.path.join(d, "bench_steady.csv"))
    bias_path = os.path.join(d, "bench_steady_bias.csv")
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6), sharey=True)
    for code, name, color in [(0, cheap, "tab:orange"), (1, reference, "tab:blue")]:
        m = t["preset"] == code
        if not m.any():
            continue
        a1.loglog(t["averaged_tau"][m], t["u_err"][m], "o-", color=color, label=name)
        a2.loglog(t["wall_s"][m], t["u_err"][m], "o-", color=color, label=name)
    try:
        b = read_csv(bias_path)
        if len(b["bias"]):
            for ax in (a1, a2):
                ax.axhline(abs(b["bias"][0]), color="tab:red", ls="--", lw=1, label=f"|bias {cheap} - {reference}|")
    except (IndexError, KeyError, ValueError):
        pass
    for ax in (a1, a2):
        readable_log(ax)
    a1.set_xlabel(r"averaged simulated time ($\tau$)")
    a2.set_xlabel("wall time of the averaging (s)")
    a1.set_ylabel(r"standard error of $u$ ($\sqrt{gd}$)")
    a1.legend(fontsize=8)
    a1.set_title("error against simulated time")
    a2.set_title("error against cost")
    save(fig, os.path.join(d, "bench_steady.png"))


if __name__ == "__main__":
    main(*sys.argv[1:4])
