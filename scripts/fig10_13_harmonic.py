"""Figs. 10-13: harmonic sweeps of the coupled and biodynamic models (5, 10, 20 mm, up and down),
Poincare sections, the shooting branch through the 7 Hz region, and Section 3.2's numbers.

Runs through the study engine (resumable; the sweeps are in OUT/data/sweeps_*/cases/*.nc).
About 3 minutes on 2 cores.

    python scripts/fig10_13_harmonic.py --out results/fig10_13 [--workers N]
"""
import argparse
from pathlib import Path

from ridebio import figures_10_13, statements_section32

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--workers", type=int, help="dask workers (default: all cores); 1 runs serially")
    args = parser.parse_args()
    (args.out / "data").mkdir(parents=True, exist_ok=True)
    files, numbers = figures_10_13(args.out, workers=args.workers)
    print(statements_section32(numbers))
    for f in files:
        print("wrote", f)
