#!/usr/bin/env python3
"""Tables and the figure of the sigma3 study (benchmarks/sigma3_study.sh) from its outputs.

Usage: sigma3_study.py OUT_DIR   (OUT_DIR holds breakable/ and unbreakable/ of two `sbfdem biaxial`
studies). Writes OUT_DIR/sigma3_study.md and, when gnuplot is installed, OUT_DIR/q_axial_strain_sigma3.png.
"""
import csv
import json
import shutil
import subprocess
import sys
from pathlib import Path


def d50(psd_csv, column):
    """Size at 50 % passing by linear interpolation in the PSD column (fraction passing by area)."""
    rows = list(csv.reader(open(psd_csv)))
    sizes = [float(r[0]) for r in rows[1:]]
    passing = [float(r[column]) for r in rows[1:]]
    for k in range(1, len(sizes)):
        if passing[k - 1] < 0.5 <= passing[k]:
            t = (0.5 - passing[k - 1]) / (passing[k] - passing[k - 1])
            return sizes[k - 1] + t * (sizes[k] - sizes[k - 1])
    return float("nan")


def series(path):
    rows = list(csv.DictReader(open(path)))
    return [{k: float(v) for k, v in r.items()} for r in rows]


def main(out):
    out = Path(out)
    lines = ["| sigma3 [MPa] | specimen | peak phi [deg] | eps_a at peak [%] | residual phi [deg] | eps_v at end [%] "
             "| B_r at 5 % | B_r at end | splits | refused | d50 start -> end [mm] |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    plot = []
    for mode in ("unbreakable", "breakable"):
        summaries = json.load(open(out / mode / "summary.json"))
        for i, s in enumerate(summaries):
            s3 = s["confining_stress_Pa"]
            d = out / mode / f"sigma3_{int(s3 / 1e3)}kPa"
            rec = series(d / "series.csv")
            at5 = min(rec, key=lambda r: abs(r["axial_strain"] - 0.05))
            ncol = len(next(csv.reader(open(d / "psd.csv")))) - 1
            refused = s["breakage"]["refused"]
            lines.append(
                f"| {s3 / 1e6:g} | {mode} | {s['peak_friction_angle_deg']:.1f} | {100 * s['axial_strain_at_peak']:.1f} "
                f"| {s['final_friction_angle_deg']:.1f} | {100 * rec[-1]['volumetric_strain']:.2f} "
                f"| {at5['hardin_br']:.4f} | {s['hardin_br']:.4f} | {s['breakage_events']} | {refused} "
                f"| {1e3 * d50(d / 'psd.csv', 1):.1f} -> {1e3 * d50(d / 'psd.csv', ncol):.1f} |")
            plot.append((d / "series.csv", f"{s3 / 1e6:g} MPa, {mode}", mode, i))
    (out / "sigma3_study.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    if shutil.which("gnuplot"):
        cmds = ["set terminal pngcairo size 900,600", f"set output '{out / 'q_axial_strain_sigma3.png'}'",
                "set datafile separator ','", "set key outside right", "set xlabel 'axial strain [%]'",
                "set ylabel 'q [MPa]'", "set title 'Biaxial test: deviator stress, breakable (solid) and unbreakable (dashed)'"]
        parts = []
        for path, title, mode, i in plot:
            dash = "dt 1" if mode == "breakable" else "dt 2"
            parts.append(f"'{path}' every ::1 using (100*$2):($6/1e6) with lines lw 2 lc {i + 1} {dash} title '{title}'")
        cmds.append("plot " + ", ".join(parts))
        subprocess.run(["gnuplot"], input="\n".join(cmds), text=True, check=True)


if __name__ == "__main__":
    main(sys.argv[1])
