"""A gyro-grade sweep over the paper's three motions, an MCAP log, and a PNG of both.

    python examples/sweep_and_plot.py [--mcap RUN.mcap] [--duration 3600] [--out sinsrot.png]

Needs matplotlib (``pip install matplotlib``, or the package's ``[plot]`` extra): the sweep
comes back as a ``pandas.DataFrame`` (pandas comes with sinsrot), one row per run. Without
``--mcap`` the script writes one with the ``sinsrot`` command (``sinsrot run static``), found
on PATH or in the repository's ``target/release``; pass ``--mcap`` to plot a log you already have.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Optional

import sinsrot

HERE = Path(__file__).resolve().parent


def find_cli() -> Optional[str]:
    """The sinsrot command: on PATH, else this checkout's release build."""
    found = shutil.which("sinsrot")
    if found:
        return found
    local = HERE.parents[2] / "target" / "release" / "sinsrot"
    return str(local) if local.is_file() else None


def write_mcap(duration_s: float, workdir: Path) -> Path:
    """`sinsrot run static --set duration_s=… --out workdir`: the run's MCAP log."""
    cli = find_cli()
    if cli is None:
        sys.exit(
            "no sinsrot command found: pass --mcap, or build it with "
            "`cargo build --release -p sins-cli`"
        )
    subprocess.run(
        [
            cli,
            "run",
            "static",
            "--set",
            f"duration_s={duration_s}",
            "--out",
            str(workdir),
            "--force",
        ],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    return workdir / "static.mcap"


# The sweep's columns that the table prints, with their headings.
TABLE = {
    "motion": "motion",
    "gyro_dph": "gyro °/h",
    "max_heading_err_deg": "max heading °",
    "delta_max_heading_err_deg": "of which tilt °",
    "max_horiz_err_m": "max horiz m",
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mcap", type=Path, help="an MCAP log written by `sinsrot run`")
    ap.add_argument("--duration", type=float, default=3600.0, help="run duration, s")
    ap.add_argument("--out", type=Path, default=Path("sinsrot.png"), help="PNG file to write")
    args = ap.parse_args()

    # The paper's §3.2 set-up at two gyro grades; every run with its zero-tilt twin. The
    # delta_ columns are run − twin: what the tilts themselves cost.
    runs = sinsrot.sweep(
        motion=("static", "land", "air"),
        gyro=[0.1, 1.0],
        tilt=[[1.2, 1.3, 1.5]],
        duration_s=args.duration,
    )
    print(
        runs[list(TABLE)].rename(columns=TABLE).to_string(index=False, float_format="{:.6g}".format)
    )

    with tempfile.TemporaryDirectory() as tmp:
        path = args.mcap or write_mcap(args.duration, Path(tmp))
        logs = sinsrot.read_mcap(path)
        meta = sinsrot.read_mcap_metadata(path)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    err, truth, nav = logs["/errors"], logs["/truth/fix"], logs["/nav/fix"]
    t_min = err["log_time_s"] / 60.0
    fig, ax = plt.subplots(2, 2, figsize=(12, 8))
    fig.suptitle(f"sinsrot: {meta['scenario']['name']} run and a gyro-grade sweep")

    for q in ("roll", "pitch", "heading"):
        ax[0, 0].plot(t_min, err[f"{q}_err_deg"], label=q)
    ax[0, 0].set(xlabel="time (min)", ylabel="attitude error (°)", title="attitude errors")
    ax[0, 0].legend()

    ax[0, 1].plot(t_min, err["north_err_m"], label="north")
    ax[0, 1].plot(t_min, err["east_err_m"], label="east")
    ax[0, 1].set(xlabel="time (min)", ylabel="position error (m)", title="position errors")
    ax[0, 1].legend()

    ax[1, 0].plot(truth["longitude"], truth["latitude"], "k", label="truth")
    ax[1, 0].plot(truth["longitude"][:1], truth["latitude"][:1], "ko", label="start")
    ax[1, 0].plot(nav["longitude"], nav["latitude"], "r--", label="navigation")
    ax[1, 0].set(xlabel="longitude (°)", ylabel="latitude (°)", title="track")
    ax[1, 0].ticklabel_format(useOffset=False)
    ax[1, 0].legend()

    labels = runs["motion"] + "\n" + runs["gyro_dph"].astype(str) + "°/h"
    ax[1, 1].bar(labels, runs["max_heading_err_deg"].abs(), label="total")
    ax[1, 1].bar(labels, runs["delta_max_heading_err_deg"].abs(), label="from the tilts")
    ax[1, 1].set(ylabel="|max heading error| (°)", yscale="log", title="sweep")
    ax[1, 1].legend()

    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
