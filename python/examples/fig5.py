"""Fig. 5 of the paper with matplotlib: base angle, overlap and pillar tip
deflection against base travel, for the active and the passive scale.

    PYTHONPATH=python python3 python/examples/fig5.py [--out DIR] [--t-end-s T]

Runs examples/engagement_active.ini and engagement_passive.ini in this
process (squama.run) and writes DIR/fig5_py.png and .pdf (default: the
current folder).
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

import squama  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = os.path.join(HERE, "..", "..", "examples")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=".", help="output folder")
    ap.add_argument("--t-end-s", type=float, default=None, help="shorter runs (s), for a quick look")
    a = ap.parse_args()
    sets = {"run.t_end_s": a.t_end_s} if a.t_end_s else None
    runs = {name: squama.run(os.path.join(EXAMPLES, "engagement_%s.ini" % name), set=sets)
            for name in ("active", "passive")}
    panels = [("base_angle_deg", r"base angle $\theta$ (deg)"),
              ("overlap_mm", "overlap (mm)"),
              ("pillar_tip_dx_mm", r"pillar tip deflection $\delta$ (mm)")]
    fig, axes = plt.subplots(len(panels), 1, figsize=(6.5, 8), sharex=True, layout="constrained")
    for name, r in runs.items():
        ts = r.timeseries
        travel = ts["base_disp_mm"]  # NaN before first contact
        for ax, (col, label) in zip(axes, panels):
            ax.plot(travel, ts[col], label="%s (max %.2f mm)" % (
                name, r.summary["max_horizontal_disp_mm"]))
            ax.set_ylabel(label)
    axes[-1].set_xlabel("base travel since first contact (mm)")
    axes[0].set_title("Scale-pillar engagement (Fig. 5)")
    # the legend outside the data, above the first panel
    axes[0].legend(loc="lower center", bbox_to_anchor=(0.5, 1.12), ncol=2, frameon=False)
    os.makedirs(a.out, exist_ok=True)
    for ext in ("png", "pdf"):
        path = os.path.join(a.out, "fig5_py." + ext)
        fig.savefig(path, dpi=150)
        print(path)


if __name__ == "__main__":
    main()
