"""The oracle keeper's save rate against the thesis's kicker: the physical limit of a keeper with
the thesis's six actions, with noise on and off (a number to know, not to assume).

    python benchmarks/oracle_limit.py --trials 2000
"""

from __future__ import annotations

import argparse
import json

from penaltyzoo.studies.limits import oracle_limit


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=2000)
    parser.add_argument("--preset", default="hfo_code")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    result = oracle_limit({"preset": args.preset}, args.trials, args.seed)
    for noise, r in result.items():
        lo, hi = r["ci95"]
        print(f"oracle vs spread[-30,30], {args.preset}, {noise}: save rate {r['save_rate']:.4f} "
              f"[{lo:.4f}, {hi:.4f}] over {r['trials']} trials")
    print(json.dumps(result))


if __name__ == "__main__":
    main()
