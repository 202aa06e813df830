#!/usr/bin/env python3
"""The word-level script check on many voices (issue 36): calibration and held-out errors.

For each LibriSpeech utterance of ../shared (251 speakers, one utterance each) the words
PocketSphinx hears (`speechface hmm recognize --recognizer words`, word-level .lab files)
are compared with three scripts: its own transcript (must pass), another speaker's
(the next utterance's in name order: must be refused), and its own with the second half
cut off (must be refused). The measures are those of pipeline/script.cpp
(check_script_words): agreement = Levenshtein matches / max(script words, heard words),
and the longest stretch of words in a row the two do not share.

The limit is chosen by 10-fold cross-validation over speakers: on nine folds, the
agreement limit with the fewest errors (false refusals + false acceptances of swapped
scripts, ties to the middle of the gap); applied to the tenth. Reported: held-out false
refusal and false acceptance counts with Wilson 95 % intervals, and the limit on all data.

The words judge only where PocketSphinx follows the voice: a mean word posterior of at least
GATE (kMinWordConfidence); the others are left to the frame check, and counted here.
An optional second pair of folders holds other voices (synthetic: espeak-ng, flite), whose
file names are VOICE_N with VOICE_M.txt another script of the same voice: reported per voice.

Usage: script_check_words.py LAB_DIR TEXT_DIR [OTHER_LAB_DIR OTHER_TEXT_DIR]
"""
import math
import os
import re
import sys

lab_dir, text_dir = sys.argv[1:3]
GATE = 0.56


def words_of(text):
    out = []
    for w in re.split(r"[^a-z0-9'\x80-\xff]+", text.lower()):
        w = w.strip("'")
        if w:
            out.append(w)
    return out


def check(script, heard):
    """(agreement, longest unshared run) as check_script_words computes them."""
    n, m = len(script), len(heard)
    d = [[0] * (m + 1) for _ in range(n + 1)]
    for i in range(n + 1):
        d[i][0] = i
    for j in range(m + 1):
        d[0][j] = j
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            d[i][j] = min(d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (script[i - 1] != heard[j - 1]))
    steps = []
    i, j = n, m
    while i > 0 or j > 0:
        if i > 0 and j > 0 and d[i][j] == d[i - 1][j - 1] + (script[i - 1] != heard[j - 1]):
            steps.append(script[i - 1] == heard[j - 1])
            i, j = i - 1, j - 1
        elif i > 0 and d[i][j] == d[i - 1][j] + 1:
            steps.append(False)
            i -= 1
        else:
            steps.append(False)
            j -= 1
    matched = sum(steps)
    run = longest = 0
    for s in steps:
        run = 0 if s else run + 1
        longest = max(longest, run)
    return (matched / max(n, m) if max(n, m) else 1.0), longest


def read_lab(path):
    rows = [l.split() for l in open(path) if len(l.split()) >= 3]
    words = [r[2] for r in rows]
    posteriors = [float(r[3]) for r in rows if len(r) >= 4]
    return words, (sum(posteriors) / len(posteriors) if posteriors else 0.0)


ids = sorted(f[:-4] for f in os.listdir(lab_dir) if f.endswith(".lab"))
heard, confidence = {}, {}
for i in ids:
    heard[i], confidence[i] = read_lab(os.path.join(lab_dir, i + ".lab"))
text = {i: words_of(open(os.path.join(text_dir, i + ".txt")).read()) for i in ids}
own, swapped, halved = [], [], []
for k, i in enumerate(ids):
    own.append(check(text[i], heard[i]))
    swapped.append(check(text[ids[(k + 1) % len(ids)]], heard[i]))
    halved.append(check(text[i][: len(text[i]) // 2], heard[i]))


def wilson(k, n):
    if n == 0:
        return (0.0, 0.0)
    z, p = 1.96, k / n
    c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, c - h), min(1.0, c + h))


MIN_WORDS = 4  # kMinWordsToJudge: fewer script words leave the decision to the frame check


def judged(k, scripts):
    return len(scripts[k]) >= MIN_WORDS and confidence[ids[k]] >= GATE


def choose(train):
    """The agreement limit with the fewest errors on `train` (own scripts must pass, another
    speaker's fail), in the middle of the widest gap among the best."""
    cands = sorted({r[0] for r, _ in train} | {0.0, 1.0})
    best = None
    for lo, hi in zip(cands, cands[1:]):
        t = (lo + hi) / 2
        errors = sum((r[0] < t) != must_refuse for r, must_refuse in train)
        if best is None or errors < best[0] or (errors == best[0] and hi - lo > best[2]):
            best = (errors, t, hi - lo)
    return best[1]


own_s = {k: text[i] for k, i in enumerate(ids)}
swap_s = {k: text[ids[(k + 1) % len(ids)]] for k in range(len(ids))}
half_s = {k: text[i][: len(text[i]) // 2] for k, i in enumerate(ids)}
rows = {}
for name, scripts, results in (("own", own_s, own), ("swapped", swap_s, swapped), ("halved", half_s, halved)):
    rows[name] = {k: (results[k][0], results[k][1], max(len(scripts[k]), len(heard[ids[k]])))
                  for k in range(len(ids)) if judged(k, scripts)}

folds = 10
errors = {"own": 0, "swapped": 0, "halved": 0}
limits = []
for f in range(folds):
    train = [(r, name == "swapped") for name in ("own", "swapped") for k, r in rows[name].items() if k % folds != f]
    t = choose(train)
    limits.append(t)
    for name in rows:
        for k, r in rows[name].items():
            if k % folds == f:
                errors[name] += (r[0] < t) != (name != "own")
n = len(ids)
t_all = choose([(r, name == "swapped") for name in ("own", "swapped") for r in rows[name].values()])
gated = sum(1 for k in range(n) if len(own_s[k]) >= MIN_WORDS and confidence[ids[k]] < GATE)
print(f"{n} utterances ({n} speakers), judged from {MIN_WORDS} script words on where the mean word posterior is "
      f">= {GATE} ({gated} below it, left to the frame check); 10 folds by speaker")
print(f"  agreement limits chosen per fold: {min(limits):.3f}..{max(limits):.3f}; on all data: {t_all:.3f}")
for name, what in (("own", "false refusals (own script)"), ("swapped", "false acceptances (another speaker's script)"),
                   ("halved", "own script with its second half cut, accepted by the agreement alone")):
    k, m = errors[name], len(rows[name])
    lo, hi = wilson(k, m)
    print(f"  held out, {what}: {k} of {m} ({100 * k / m:.1f} %, 95 % CI {100 * lo:.1f}-{100 * hi:.1f} %)")
for name in rows:
    a = sorted(r[0] for r in rows[name].values())
    share = sorted(r[1] / r[2] for r in rows[name].values())
    print(f"  {name:8s} agreement min {a[0]:.2f} p5 {a[len(a) // 20]:.2f} median {a[len(a) // 2]:.2f} "
          f"max {a[-1]:.2f}; longest unshared run / words: median {share[len(share) // 2]:.2f} "
          f"p95 {share[len(share) * 19 // 20]:.2f} max {share[-1]:.2f}")

if len(sys.argv) > 4:
    other_labs, other_texts = sys.argv[3:5]
    voices = {}
    for f in sorted(os.listdir(other_labs)):
        if not f.endswith(".lab"):
            continue
        name = f[:-4]
        voice, number = name.rsplit("_", 1)
        words, conf = read_lab(os.path.join(other_labs, f))
        own_text = words_of(open(os.path.join(other_texts, name + ".txt")).read())
        count = len([x for x in os.listdir(other_texts) if x.startswith(voice + "_") and x.endswith(".txt")])
        other_text = words_of(open(os.path.join(other_texts, f"{voice}_{int(number) % count + 1}.txt")).read())
        v = voices.setdefault(voice, [0, 0, 0, 0])  # clips, judged by words, own refused, other accepted
        v[0] += 1
        if len(own_text) >= MIN_WORDS and conf >= GATE:
            v[1] += 1
            v[2] += check(own_text, words)[0] < t_all
            v[3] += check(other_text, words)[0] >= t_all
    print(f"other voices (limit {t_all:.3f}): voice: clips, judged by the words, own script refused, another accepted")
    for voice, (c, j, r, a) in voices.items():
        print(f"  {voice}: {c}, {j}, {r}, {a}")

# The stretch rule (WordCheck::parts without the frames' doubt): a run of unshared words of
# kPartingRunShareAlone of the words refuses on its own.
ALONE = 0.45
for name in ("own", "halved"):
    r = rows[name].values()
    caught = sum(1 for a, run, words in r if a < t_all or (run >= 4 and run / words >= ALONE))
    print(f"  {name}: refused by agreement < {t_all:.3f} or an unshared stretch of >= {ALONE} of the words: "
          f"{caught} of {len(r)}")
