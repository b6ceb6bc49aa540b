#!/usr/bin/env python3
"""The interim figures of EVOLVABILITY.md, from the committed data beside this file (standard library only):
the pre-registered primary hypotheses P1-P4, S1 (uncorrected, its family not yet run), T1 and T2 on the four
conditions run so far. Usage: python3 docs/reproduction/evolvability/interim.py"""
import csv
import json
import math
import os
import statistics

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "data")


def retests(condition, stage, name="learning"):
    summary = json.load(open(os.path.join(DATA, condition, "summary.json")))
    out = []
    for run in summary["perRun"]:
        test = [t for t in run["stages"][stage]["retests"] if t["name"] == name][0]
        out.append(test)
    return out


def mann_whitney_exact(a, b):
    """Two-sided exact p of U by enumerating the permutation distribution of the pooled ranks (ties: mid-ranks)."""
    pooled = sorted(a + b)
    ranks = {}
    i = 0
    while i < len(pooled):
        j = i
        while j + 1 < len(pooled) and pooled[j + 1] == pooled[i]:
            j += 1
        for k in range(i, j + 1):
            ranks.setdefault(pooled[k], (i + j) / 2 + 1)
        i = j + 1
    all_ranks = [ranks[x] for x in a + b]
    n = len(a)
    observed = sum(ranks[x] for x in a)
    mean = n * (len(all_ranks) + 1) / 2
    # distribution of the rank sum of n of the pooled ranks: dynamic programming over (count, sum*2)
    dist = [dict() for _ in range(n + 1)]
    dist[0][0] = 1
    for r in all_ranks:
        twice = int(round(2 * r))
        for c in range(n, 0, -1):
            for s, w in dist[c - 1].items():
                dist[c][s + twice] = dist[c].get(s + twice, 0) + w
    total = math.comb(len(all_ranks), n)
    far = abs(observed - mean)
    extreme = sum(w for s, w in dist[n].items() if abs(s / 2 - mean) >= far - 1e-9)
    u = observed - n * (n + 1) / 2
    return u, extreme / total


def wilcoxon_exact(diffs):
    """Two-sided exact p of the signed-rank statistic (zeros dropped; no ties among |d| in these data)."""
    d = [x for x in diffs if x != 0]
    order = sorted(range(len(d)), key=lambda i: abs(d[i]))
    rank = {i: k + 1 for k, i in enumerate(order)}
    w_minus = sum(rank[i] for i in range(len(d)) if d[i] < 0)
    w = min(w_minus, sum(rank.values()) - w_minus)
    n = len(d)
    count = sum(1 for mask in range(1 << n) if sum(k + 1 for k in range(n) if mask >> k & 1) <= w)
    return w, min(1.0, 2 * count / 2 ** n)


def holm(ps):
    order = sorted(range(len(ps)), key=lambda i: ps[i])
    adjusted = [0.0] * len(ps)
    running = 0.0
    for k, i in enumerate(order):
        running = max(running, min(1.0, (len(ps) - k) * ps[i]))
        adjusted[i] = running
    return adjusted


e5 = [t["mean"] for t in retests("E5_binary_min_t5", 2)]
e5raw = [t["mean"] for t in retests("E5_raw_min_t5", 2)]
e1 = [t["mean"] for t in retests("E1_min_t5", 0)]
e4 = [t["mean"] for t in retests("E4_binary_min_t5", 0)]
print("E5.3 re-test means (binary min t5):", [round(x, 3) for x in e5])
print("P1: E5.3 re-test median %.3f (expected >= 1.0)" % statistics.median(e5))

check = json.load(open(os.path.join(HERE, "checks", "E5_binary_min_t5.json")))
text = json.dumps(check)
touches = retests("E5_binary_min_t5", 2)
md = open(os.path.join(HERE, "checks", "E5_binary_min_t5.md")).read()
rows = [line for line in md.splitlines() if line.startswith("| ") and line.split("|")[1].strip().isdigit()]
learning_rows = [r for r in rows if r.count("|") > 11]
relative = [r.split("|")[-2].strip().split(" / ")[1].startswith("yes") for r in learning_rows]
fewer_wrong = [t["meanWrongTouches"] < t["meanRightTouches"] for t in touches]
p2 = sum(1 for r, f in zip(relative, fewer_wrong) if r and f)
print("P2: %d of 10 runs at >= 1/2 their latch's mean with fewer wrong than right touches (expected >= 6)" % p2)

u3, p3 = mann_whitney_exact(e5, e1)
u4, p4 = mann_whitney_exact(e5, e4)
h3, h4 = holm([p3, p4])
print("P3: E5.3 %.3f vs E1 %.3f: U = %g, exact two-sided p = %.3g (Holm over P3, P4: %.3g)"
      % (statistics.median(e5), statistics.median(e1), u3, p3, h3))
print("P4: E5.3 %.3f vs E4 %.3f: U = %g, exact two-sided p = %.3g (Holm over P3, P4: %.3g)"
      % (statistics.median(e5), statistics.median(e4), u4, p4, h4))

w1, s1 = wilcoxon_exact([b - r for b, r in zip(e5, e5raw)])
print("S1 (uncorrected; S2-S4 not yet run): binary %.3f vs raw %.3f, paired, %d of 10 runs higher, W = %g, p = %.3g"
      % (statistics.median(e5), statistics.median(e5raw), sum(b > r for b, r in zip(e5, e5raw)), w1, s1))


def by_generation(condition, stage_name, retest):
    out = []
    for run in range(10):
        path = os.path.join(DATA, condition, "run-%03d" % run, "retests-by-generation.csv")
        rows = {int(r["generation"]): float(r["mean"]) for r in csv.DictReader(open(path))
                if r["stageName"] == stage_name and r["retest"] == retest}
        out.append(rows)
    return out


gens = by_generation("E5_binary_min_t5", "learning", "learning")
learners = [i for i in range(10) if relative[i] and fewer_wrong[i]]
t1 = sum(1 for i in learners if gens[i][5] >= e5[i] / 2)
print("T1: in %d of the %d learner runs the generation-5 re-test is >= 1/2 the final one (a majority expected)"
      % (t1, len(learners)))
diffs = [e5[i] - gens[i][30] for i in range(10)]
w2, t2 = wilcoxon_exact(diffs)
print("T2: final minus generation 30, median %.3f (10 %% of the final median: %.3f); paired W = %g, p = %.3g"
      % (statistics.median(diffs), statistics.median(e5) / 10, w2, t2))
