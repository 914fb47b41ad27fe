"""A long mutation campaign: ``python tests/fuzz/campaign.py --files 20000 --seed 7``.

Mutates the shipped controllers and the test data (``oracle.mutate``), runs each file through
``oracle.check`` (load → evaluate → compile → convert → load) with RuntimeWarnings as errors,
prints the count of crashes by kind and, with ``--save``, keeps each crashing file in
``tests/fuzz/corpus/`` (which the test suite then replays). Exit status 1 if anything crashed.
"""

from __future__ import annotations

import argparse
import collections
import hashlib
import random
import sys
import time
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import oracle


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--files", type=int, default=20000, help="mutated files to try")
    parser.add_argument("--seed", type=int, default=7, help="campaign seed")
    parser.add_argument("--save", action="store_true", help="keep crashes in the corpus")
    args = parser.parse_args()
    warnings.simplefilter("error", RuntimeWarning)
    rng = random.Random(args.seed)
    seeds = oracle.seeds()
    crashes: collections.Counter[str] = collections.Counter()
    stages: collections.Counter[str] = collections.Counter()
    start = time.perf_counter()
    for i in range(args.files):
        name, fmt, text = rng.choice(seeds)
        mutated = oracle.mutate(text, rng)
        try:
            stages[oracle.check(mutated, fmt, seed=i)] += 1
        except oracle.Crash as crash:
            kind = str(crash).splitlines()[0][:100]
            crashes[kind] += 1
            if args.save:
                digest = hashlib.sha1(mutated.encode("utf-8", "surrogatepass")).hexdigest()
                path = oracle.CORPUS / f"campaign-{digest[:10]}.{fmt}"
                path.write_text(mutated, encoding="utf-8", errors="surrogatepass")
            print(f"crash in mutation {i} of {name}: {kind}", file=sys.stderr)
    seconds = time.perf_counter() - start
    print(f"{args.files} mutated files (seed {args.seed}) in {seconds:.0f} s: "
          f"{stages['passed']} passed the pipeline, {stages['rejected']} rejected with a "
          f"project error, {sum(crashes.values())} crashes")
    for kind, count in crashes.most_common():
        print(f"{count:6d}  {kind}")
    return 1 if crashes else 0


if __name__ == "__main__":
    sys.exit(main())
