"""Fig. 2: natural frequencies of the linearized coupled model versus k3 and kc.

    python scripts/fig02_natural_frequencies.py --out results/fig02
"""
import argparse
import json
from pathlib import Path

from ridebio import figure_2, natural_frequency_table

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    out = parser.parse_args().out
    (out / "data").mkdir(parents=True, exist_ok=True)
    table, data = natural_frequency_table()
    (out / "data" / "natural_frequencies.json").write_text(json.dumps(data, indent=1))
    print(table)
    for f in figure_2(out, progress=True):
        print("wrote", f)
