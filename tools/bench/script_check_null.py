#!/usr/bin/env python3
"""The script check against the recording's own null (issue 36): calibration and held-out errors.

Reads tools/bench/script_check_null.sh's gaps.tsv. Each row is one recording checked against
one script (its own: must pass; another's: must be refused) by `animate --trust-script`: the
frame check's whole-clip mean gap and worst window (nats/frame, free recognition minus the
aligned path), the null (the same script's phones backwards, aligned to the same audio), and
the word check (whether the words decide, and the product's final verdict).

The frame check refuses when the worst window is over WINDOW, or the mean is over MEAN and
over SHARE x the null. SHARE is chosen by 10-fold cross-validation over the LibriSpeech
speakers (one utterance each, so folds by utterance are folds by speaker): on nine folds the
share with the fewest errors (false refusals + false acceptances), ties to the middle of the
best range; applied to the tenth. The espeak-ng voices are never used to choose; they are
reported per voice. Wilson 95 % intervals for every rate.

Usage: script_check_null.py GAPS_TSV [MODEL]
"""
import json
import math
import os
import sys
from collections import defaultdict

WINDOW = 8.0  # the model's window limit (calibrated per model; not chosen here)
# The grid: the mean limit (3.4 = the old absolute limit) and the share of the null above
# which the mean refuses (0: the old rule, any share).
MEANS = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.4]
SHARES = [0.0] + [round(0.30 + 0.05 * i, 2) for i in range(14)]
FOLDS = 10

rows = []
for line in open(sys.argv[1]):
    f = line.rstrip("\n").split("\t")
    if len(f) < 13:
        continue
    rows.append(dict(set=f[0], voice=f[1], clip=f[2], own=f[3] == "own", hmms=f[4], mean=float(f[5]),
                     window=float(f[6]), null=float(f[7]), null_window=float(f[8]), decides=f[9] == "1",
                     agreement=float(f[10]), confidence=float(f[11]), product=f[12] == "1"))


# A model's calibration raises a default limit on its own evidence (pipeline/script.cpp,
# calibrated_limit, with_model_limits): the recordings heard by the many voices' HMMs are
# checked with their calibration's limits worked out from the defaults under test.
MODEL = sys.argv[2] if len(sys.argv) > 2 else "assets/model"


def evidence(folder):
    path = os.path.join(folder, "info.json")
    return json.load(open(path)).get("script_check") if os.path.exists(path) else None


EVIDENCE = {"own": evidence(MODEL), "many-voices": evidence(os.path.join(MODEL, "many-voices"))}


def calibrated(fallback, count, own_max, wrong_min):
    if count < 5 or wrong_min <= own_max:
        return fallback
    return max(fallback, min(1.25 * own_max, 0.5 * (own_max + wrong_min)))


def model_limits(hmms, setting):
    mean_limit, share = setting
    e = EVIDENCE.get(hmms)
    if not e:
        return mean_limit, share, WINDOW
    if "own_mean_max" in e:
        mean_limit = calibrated(mean_limit, e.get("adapted", 0), e["own_mean_max"], e["wrong_mean_min"])
    window = calibrated(WINDOW, e.get("utterances", 0), e["own_window_max"], e["wrong_window_min"]) \
        if "own_window_max" in e else e.get("max_window_gap", WINDOW)
    if "own_share_max" in e:
        share = calibrated(share, e.get("shared", 0), e["own_share_max"], e["wrong_share_min"])
    return mean_limit, share, window


def frames_pass(r, setting):
    if r["hmms"] == "error":  # a script animate could not align at all: refused
        return False
    mean_limit, share, window = model_limits(r["hmms"], setting)
    if r["window"] > window:
        return False
    near_null = r["null"] < 0 or r["mean"] > share * r["null"]
    return not (r["mean"] > mean_limit and near_null)


OLD = (3.4, 0.0)


def errors(rs, setting):
    return sum(1 for r in rs if frames_pass(r, setting) != r["own"])


def wilson(k, n):
    if n == 0:
        return (0.0, 0.0)
    z = 1.96
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def rate(k, n):
    lo, hi = wilson(k, n)
    return "%d of %d (%.1f %%, %.1f-%.1f %%)" % (k, n, 100.0 * k / max(n, 1), 100 * lo, 100 * hi)


def choose(rs):
    """The setting with the fewest errors; among ties the middle mean limit, then the middle share."""
    scores = {(m, sh): errors(rs, (m, sh)) for m in MEANS for sh in SHARES}
    best = min(scores.values())
    tied = sorted(k for k, e in scores.items() if e == best)
    means = sorted({m for m, _ in tied})
    m = means[len(means) // 2]
    shares = [sh for mm, sh in tied if mm == m]
    return (m, shares[len(shares) // 2])


libri = [r for r in rows if r["set"] == "librispeech"]
speakers = sorted({r["voice"] for r in libri})
fold_of = {s: i % FOLDS for i, s in enumerate(speakers)}
held = []  # (row, share chosen without its fold)
chosen = []
for k in range(FOLDS):
    train = [r for r in libri if fold_of[r["voice"]] != k]
    share = choose(train)
    chosen.append(share)
    held += [(r, share) for r in libri if fold_of[r["voice"]] == k]

print("folds chose (mean limit, share) %s; on all LibriSpeech data: %s" % (sorted(chosen), choose(libri)))
for name, select in [("every reader (frame check alone)", lambda r: True),
                     ("readers the words do not judge", lambda r: not r["decides"])]:
    own = [(r, s) for r, s in held if r["own"] and select(r)]
    other = [(r, s) for r, s in held if not r["own"] and select(r)]
    fr_new = sum(1 for r, s in own if not frames_pass(r, s))
    fa_new = sum(1 for r, s in other if frames_pass(r, s))
    fr_old = sum(1 for r, _ in own if not frames_pass(r, OLD))
    fa_old = sum(1 for r, _ in other if frames_pass(r, OLD))
    print("LibriSpeech, %s:" % name)
    print("  own refused:   null %s | absolute only %s" % (rate(fr_new, len(own)), rate(fr_old, len(own))))
    print("  other accepted: null %s | absolute only %s" % (rate(fa_new, len(other)), rate(fa_old, len(other))))

# The product: the words where they decide, else the frame check with the held-out share.
own = [(r, s) for r, s in held if r["own"]]
other = [(r, s) for r, s in held if not r["own"]]
def product(r, s):
    return r["product"] if r["decides"] else frames_pass(r, s)
print("LibriSpeech, the product (words where they decide, else frames with the held-out share):")
print("  own refused:    %s" % rate(sum(1 for r, s in own if not product(r, s)), len(own)))
print("  other accepted: %s" % rate(sum(1 for r, s in other if product(r, s)), len(other)))

share = choose(libri)
by_voice = defaultdict(list)
for r in rows:
    if r["set"] != "librispeech":
        by_voice[r["voice"]].append(r)
print("espeak-ng with %s (never used to choose): voice, own refused, other accepted (old rule)" % (share,))
for v, rs in sorted(by_voice.items()):
    o = [r for r in rs if r["own"]]
    w = [r for r in rs if not r["own"]]
    def verdict(r):
        return r["product"] if r["decides"] else frames_pass(r, share)
    def old(r):
        return r["product"] if r["decides"] else frames_pass(r, OLD)
    print("  %-16s %s | %s   (%d | %d)" % (v, rate(sum(1 for r in o if not verdict(r)), len(o)),
                                          rate(sum(1 for r in w if verdict(r)), len(w)),
                                          sum(1 for r in o if not old(r)), sum(1 for r in w if old(r))))

def share_of(r):
    return r["mean"] / r["null"] if r["null"] > 0 else float("nan")


own_shares = sorted(share_of(r) for r in libri if r["own"] and r["null"] > 0)
other_shares = sorted(share_of(r) for r in libri if not r["own"] and r["null"] > 0)
print("LibriSpeech scripts animate could not align at all (more phones than frames; refused): %d own, %d other" % (
    sum(1 for r in libri if r["hmms"] == "error" and r["own"]), sum(1 for r in libri if r["hmms"] == "error" and not r["own"])))
if own_shares and other_shares:
    print("LibriSpeech mean / null: own median %.3f, 95th percentile %.3f, largest %.3f; others' smallest %.3f, "
          "5th percentile %.3f" % (own_shares[len(own_shares) // 2], own_shares[int(0.95 * (len(own_shares) - 1))],
                                   own_shares[-1], other_shares[0], other_shares[int(0.05 * (len(other_shares) - 1))]))
