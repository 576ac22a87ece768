"""Figs. 14-16: Monte Carlo ensembles on random roads (300 samples each) against eq. (11).

Runs through the study engine (resumable; samples in OUT/data/ensemble_*/cases). On 2 cores the
constant damper takes about 5.5 minutes, the bilinear one about 7 (its samples need more Newton
iterations: 775 s of worker time against 631 s); ``--damper both`` (the default) runs the constant damper (the
paper's Section 3 choice) and the bilinear one of eq. (4), and reports how far the latter moves
the spectra. ``--sg-unit rad`` reads the paper's road values per rad/m instead of per cycle/m.

    python scripts/fig14_16_random_roads.py --out results/fig14_16 [--workers N] [--damper both]
"""
import argparse
from pathlib import Path

from ridebio import figures_14_16, statements_section33

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--workers", type=int, help="dask workers (default: all cores); 1 runs serially")
    parser.add_argument("--damper", choices=["constant", "bilinear", "both"], default="both")
    parser.add_argument("--sg-unit", choices=["cycle", "rad"], default="cycle",
                        help="read S_g(Omega_ref) per cycle/m (the paper's stated unit, default) or per rad/m")
    args = parser.parse_args()
    (args.out / "data").mkdir(parents=True, exist_ok=True)
    runs = {}
    for damper in (["constant", "bilinear"] if args.damper == "both" else [args.damper]):
        files, runs[damper] = figures_14_16(args.out, workers=args.workers, damper=damper, sg_unit=args.sg_unit)
        for f in files:
            print("wrote", f)
    first, *rest = runs.values()
    report = statements_section33(first, rest[0] if rest else None)
    (args.out / "statements_section33.md").write_text(report + "\n")
    print(report)
