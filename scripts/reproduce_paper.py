"""Every implemented figure of the paper and report.md (same as ``ridebio reproduce --out DIR``).

    python scripts/reproduce_paper.py --out results/paper
"""
import argparse
from pathlib import Path

from ridebio import reproduce

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    reproduce(parser.parse_args().out, progress=True)
