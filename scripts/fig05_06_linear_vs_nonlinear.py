"""Figs. 5 and 6: x_g = 0.14 m at 10 Hz, nonlinear against linearized models, both dampers.

    python scripts/fig05_06_linear_vs_nonlinear.py --out results/fig05_06
"""
import argparse
from pathlib import Path

from ridebio import figures_5_6

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    out = parser.parse_args().out
    (out / "data").mkdir(parents=True, exist_ok=True)
    files, numbers = figures_5_6(out)
    for f in files:
        print("wrote", f)
