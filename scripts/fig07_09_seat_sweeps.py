"""Figs. 7-9: peak loads and HIC15 against kappa3 (10 Hz, 1 Hz) and zeta3, x_g = 0.10 m, both dampers.

Runs through the study engine (resumable; the grids are in OUT/data/fig0*_*/results.nc).

    python scripts/fig07_09_seat_sweeps.py --out results/fig07_09 [--workers N]
"""
import argparse
from pathlib import Path

from ridebio import figures_7_8_9

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--workers", type=int, help="dask workers (default: all cores); 1 runs serially")
    args = parser.parse_args()
    (args.out / "data").mkdir(parents=True, exist_ok=True)
    files, numbers = figures_7_8_9(args.out, workers=args.workers)
    for name, n in numbers.items():
        print(f"{name}: {n['cases']} cases in {n['wall_time_s']:.1f} s")
    for f in files:
        print("wrote", f)
