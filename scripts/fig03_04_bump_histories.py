"""Figs. 3 and 4: bump histories for x_g = 0.02 m and 0.10 m at 1, 5, 10 and 20 Hz, both dampers.

    python scripts/fig03_04_bump_histories.py --out results/fig03_04
"""
import argparse
from pathlib import Path

from ridebio import figures_3_4, section_31_statements

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    out = parser.parse_args().out
    (out / "data").mkdir(parents=True, exist_ok=True)
    files, summaries = figures_3_4(out, progress=True)
    print(section_31_statements(summaries))
    for f in files:
        print("wrote", f)
