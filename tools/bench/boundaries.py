#!/usr/bin/env python3
"""Phone-boundary accuracy of a forced alignment against the true labels (issue 14).

Usage: boundaries.py TRUE_LAB_DIR ALIGNED_LAB_DIR [OFFSET_MS]
Both folders hold HTK label files (start end phone, 100 ns units) of the same utterances;
the aligned ones at phone or state level (`hmm align`). The starts of the phones other
than silences (sil, sp) are paired in order, so the two must hold the same phone sequence
(forced alignment to the true phones gives that). OFFSET_MS is added to the aligned times
(to measure a constant convention offset). Prints the share within 10, 20 and 40 ms.
"""
import pathlib
import re
import statistics
import sys

SILENCES = {"sil", "sp", "pau", "SIL"}


def starts(path):
    """(phone, start in ms) of every phone; phone-level or HTK state-level labels
    ("start end sN PHONE" on a phone's first state, "start end sN" on the others)."""
    out = []
    for line in path.read_text().splitlines():
        parts = line.split()
        if len(parts) == 4:
            phone = parts[3]
        elif len(parts) == 3 and not re.fullmatch(r"s[0-9]+", parts[2]):
            phone = parts[2]
        else:
            continue
        if phone not in SILENCES:
            out.append((phone, int(parts[0]) / 1e4))
    return out


def main():
    true_dir, aligned_dir = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    offset = float(sys.argv[3]) if len(sys.argv) > 3 else 0.0
    errors = []
    for aligned in sorted(aligned_dir.glob("*.lab")):
        truth = starts(true_dir / aligned.name)
        hyp = starts(aligned)
        if [p for p, _ in truth] != [p for p, _ in hyp]:
            sys.exit(f"{aligned.name}: the phone sequences differ")
        errors += [h + offset - t for (_, t), (_, h) in zip(truth, hyp)]
    if not errors:
        sys.exit("no phones compared")
    absolute = [abs(e) for e in errors]
    share = lambda ms: 100.0 * sum(a <= ms for a in absolute) / len(absolute)
    print(f"{len(errors)} phone starts: within 10 ms {share(10):.1f} %, 20 ms {share(20):.1f} %, "
          f"40 ms {share(40):.1f} %; median |error| {statistics.median(absolute):.1f} ms, "
          f"mean signed error {statistics.fmean(errors):+.1f} ms")


main()
