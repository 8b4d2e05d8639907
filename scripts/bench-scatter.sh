#!/usr/bin/env bash
# "Scatter at a tenth of its cost" (issue 9): final.yaml's Scatter layer against the faster
# estimators — MIS on the way out, the light cache, each with and without empty-space skipping,
# and graphs/final-fast.yaml as it ships — side by side in one run, on the MRI head and on the CT
# head beside the project (unresampled, 256² by default; skipped when the data is absent).
#
# For each scene: a reference from final.yaml's own estimator (the paper's, 64 primary x 16
# secondary rays) at --passes accumulation passes; then every variant over --seeds seeds, each
# rendered once after an untimed warm-up at 8x8 in the same process (shaders compiled). Time is
# the GPU time of the Scatter pass plus, for the light cache, its build, counted in full in every
# render (strata render --profile); error is the RMSE of the Scatter layer against the reference,
# and beside it the layer's mean over the reference's (a cache's bias hides under RMSE's noise).
# The other passes run with one sample (their layers are not measured).
#
# Prints docs/performance.md's table (time and error of each variant, the time it needs to reach the
# paper's error and the error it reaches in the paper's time, from err² = bias² + c/time fitted
# to its points) and writes results.csv, table.md and tradeoff.png (gnuplot) to --out.
#
# Usage: bash scripts/bench-scatter.sh [--size 512] [--ct-size 256] [--passes 16] [--seeds 4]
#                                      [--out out/bench-scatter] [--ct-data FILE] [--quick]
#                                      [--variants REGEX] [--scenes mri,ct]
#   --quick: 64x64 both, 16 passes, 2 seeds — checks the script in minutes.
#   --passes was --frames before shots existed; --frames still works.
#   --ct-data: the CT head's raw file, where scripts/bench/ct_final.yaml's relative path does
#   not reach it (a worktree elsewhere than beside ../shared).
#   --variants: only the variant families whose names match (the paper's and final-fast's are
#   always measured), e.g. --variants '^MIS$|^light cache$' for a full-size run in an hour.
#   --scenes: mri, ct or both (default).
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/app/strata ] || { echo "build first (bash scripts/build.sh)"; exit 1; }
command -v python3 >/dev/null || { echo "needs python3 (scripts/setup.sh installs it)"; exit 1; }
exec python3 - "$@" <<'PY'
import csv, math, os, re, statistics, subprocess, sys, time

args = sys.argv[1:]
def opt(name, default):
    if name in args:
        i = args.index(name)
        return args[i + 1]
    return default
quick = "--quick" in args
size = int(opt("--size", "64" if quick else "512"))
ct_size = int(opt("--ct-size", "64" if quick else "256"))
passes = int(opt("--passes", opt("--frames", "16")))
seeds = int(opt("--seeds", "2" if quick else "4"))
out = os.path.abspath(opt("--out", "out/bench-scatter"))
strata = os.path.abspath("build/app/strata")
root = os.getcwd()
os.makedirs(out, exist_ok=True)

# The other passes of final.yaml cost time but are not measured here.
CHEAP = ["beauty.diffuse_samples=1", "beauty.specular_samples=1", "ao.rays=1", "ao.steps=1"]

def derive(src, dst, warm=False, cache=False, unresample=False, volume=None):
    """A copy of graph `src` with absolute paths, the Scatter layer in its EXR, optionally an
    8x8 camera (the warm-up), a LightCache for sss (as final-fast.yaml has) and the volume at
    its own resolution."""
    text = open(src).read()
    base = os.path.dirname(os.path.abspath(src))
    def absolute(m):
        p = m.group(2)
        return m.group(1) + (p if os.path.isabs(p) else os.path.normpath(os.path.join(base, p)))
    # Input files only (Volume, Environment); the Output's stays relative, under -o.
    text = "\n".join(re.sub(r"(\bpath: )([^,}\s]+)", absolute, l)
                     if re.search(r"type: (Volume|Environment)", l) else l
                     for l in text.splitlines())
    if volume:
        text = "\n".join(re.sub(r"(\bpath: )([^,}\s]+)", lambda m: m.group(1) + volume, l)
                         if "type: Volume" in l else l for l in text.splitlines())
    if unresample:
        text = re.sub(r", resample: \[[^\]]*\]", "", text)
    if warm:
        text = re.sub(r"width: \d+, height: \d+", "width: 8, height: 8", text)
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if re.match(r"\s*out: \{type: Output", line) and "layers:" not in line:
            lines[i] = line.rstrip()[:-1] + ", layers: [sss]}"
    if cache and "LightCache" not in text:
        vol = re.search(r"hit: \{type: FirstHit, volume: (\w+)", text).group(1)
        for i, line in enumerate(lines):
            m = re.match(r"(\s*)sss: \{type: Scatter(.*)\}\s*$", line)
            if m:
                tf = re.search(r"transfer: (\w+)", line).group(1)
                sky = re.search(r"environment: (\w+)", line).group(1)
                lines[i] = line.rstrip()[:-1] + ", light_cache: sss_cache}"
                lines.insert(i, f"{m.group(1)}sss_cache: {{type: LightCache, volume: {vol}, "
                                f"transfer: {tf}, environment: {sky}}}")
                break
    open(dst, "w").write("\n".join(lines) + "\n")
    return dst

def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        sys.exit("failed: " + " ".join(cmd) + "\n" + r.stdout)
    return r.stdout

def sets(pairs):
    return [a for p in pairs for a in ("--set", p)]

def scatter_error(exr, ref):
    """The Scatter layer's RMSE against the reference, and its mean over the reference's: RMSE at
    these counts is mostly noise, and a bias of the layer's mean can hide under it."""
    r = subprocess.run([strata, "compare", exr, ref], stdout=subprocess.PIPE, text=True)
    for line in r.stdout.splitlines():
        f = line.split()
        if f and f[0] == "scatter":
            return float(f[1]), float(f[5]) / float(f[6])
    sys.exit("no scatter layer in " + exr)

def measure(name, warm, full, variant_sets, size_arg, ref):
    times, mses, ratios = [], [], []
    for s in range(1, seeds + 1):
        d = os.path.join(out, "renders", name, str(s))
        os.makedirs(d, exist_ok=True)
        log = run([strata, "render", warm, full, "--profile", "--seed", str(1000 + s), "-o", d,
                   "--size", size_arg] + sets(CHEAP + variant_sets))
        timed = log.split("[2/2]")[1]
        ms = 0.0
        for line in timed.splitlines():
            f = line.split()
            if len(f) == 4 and f[1] in ("Scatter", "LightCache"):
                ms += float(f[2])
        exr = [x for x in os.listdir(d) if x.endswith(".exr")][0]
        times.append(ms)
        rmse, ratio = scatter_error(os.path.join(d, exr), ref)
        mses.append(rmse ** 2)
        ratios.append(ratio)
    return statistics.median(times), math.sqrt(sum(mses) / len(mses)), statistics.mean(ratios)

def fit(points):
    """err² = b² + c/t through a family's (time, error) points, least squares in (1/t, err²)."""
    xs = [1 / t for t, e in points]
    ys = [e * e for t, e in points]
    if len(points) == 1:
        return 0.0, ys[0] / xs[0]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    c = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else my / mx
    b2 = max(0.0, my - c * mx)
    return b2, max(c, 1e-30)

def scene(label, graph, size_px, unresample, volume=None):
    print(f"\n== {label}: {graph} at {size_px}x{size_px}", flush=True)
    size_arg = f"{size_px}x{size_px}"
    g = os.path.join(out, "graphs")
    os.makedirs(g, exist_ok=True)
    tag = re.sub(r"\W", "_", label)
    plain = derive(graph, f"{g}/{tag}.yaml", unresample=unresample, volume=volume)
    plain_warm = derive(graph, f"{g}/{tag}_warm.yaml", warm=True, unresample=unresample, volume=volume)
    cached = derive(graph, f"{g}/{tag}_cache.yaml", cache=True, unresample=unresample, volume=volume)
    cached_warm = derive(graph, f"{g}/{tag}_cache_warm.yaml", warm=True, cache=True,
                         unresample=unresample, volume=volume)
    refdir = os.path.join(out, "reference", tag)
    exrs = lambda d: [os.path.join(d, x) for x in os.listdir(d) if x.endswith(".exr")]
    if not os.path.isdir(refdir) or not exrs(refdir) or "--rerender" in args:
        t0 = time.time()
        print(f"reference: the paper's estimator, {passes} passes ...", flush=True)
        run([strata, "render", plain, "--passes", str(passes), "--seed", "9000", "-o", refdir,
             "--size", size_arg] + sets(CHEAP))
        print(f"  ({time.time() - t0:.0f} s)", flush=True)
    ref = exrs(refdir)[0]
    # final-fast.yaml's settings for the Scatter layer (and its cache, when it has one).
    ff = open("graphs/final-fast.yaml").read()
    sss_line = re.search(r"\n\s*sss: \{([^\n]*)\}", ff).group(1)
    cache_m = re.search(r"\n\s*sss_cache: \{([^\n]*)\}", ff)
    def params(line, node, skip=("type", "hit", "environment", "transfer", "volume",
                                 "light_cache")):
        return [f"{node}.{k.strip()}={v.strip()}" for k, v in
                (kv.split(":", 1) for kv in line.split(", ")) if k.strip() not in skip]
    fast_sets = params(sss_line, "sss") + (params(cache_m.group(1), "sss_cache") if cache_m else [])
    fast_graphs = (cached_warm, cached) if cache_m else (plain_warm, plain)
    mis = lambda p, m, skip: [f"sss.primary={p}", f"sss.secondary={m}", "sss.sampler=mis",
                              "sss.random=r2", f"sss.skip_empty={skip}"]
    # The light cache at its defaults (resolution 16, 64 directions, a 2-voxel march), the
    # miss rays by MIS as the traced variant's; "step 1" measures what the coarser march costs.
    cache = lambda p, skip, extra=(): [f"sss.primary={p}", "sss.random=r2", "sss.sampler=mis",
                                       f"sss.skip_empty={skip}",
                                       f"sss_cache.skip_empty={skip}"] + list(extra)
    families = [
        ("paper (final.yaml)", [("64/16", plain_warm, plain, [])]),
        ("paper, skipping", [("64/16", plain_warm, plain, ["sss.skip_empty=true"])]),
        ("MIS", [(f"{p}/{m}", plain_warm, plain, mis(p, m, "false"))
                 for p, m in ((4, 1), (8, 1), (16, 1), (32, 1))]),
        ("MIS, 2 secondary", [(f"{p}/{m}", plain_warm, plain, mis(p, m, "false"))
                              for p, m in ((8, 2), (16, 2))]),
        ("MIS, skipping", [(f"{p}/{m}", plain_warm, plain, mis(p, m, "true"))
                           for p, m in ((16, 1),)]),
        ("light cache", [(f"{p}", cached_warm, cached, cache(p, "false")) for p in (8, 16, 32)]),
        ("light cache, skipping", [(f"{p}", cached_warm, cached, cache(p, "true"))
                                   for p in (16,)]),
        ("light cache, step 1", [(f"{p}", cached_warm, cached, cache(p, "false",
                                                                     ["sss_cache.step=1"]))
                                 for p in (16,)]),
        ("final-fast.yaml", [("as shipped", fast_graphs[0], fast_graphs[1], fast_sets)]),
    ]
    # --variants REGEX keeps the families it matches (the paper's and final-fast's always: the
    # table is measured against the one and judges the other), for a shorter run at full size.
    keep = opt("--variants", None)
    if keep:
        families = [f for f in families
                    if f[0] in ("paper (final.yaml)", "final-fast.yaml") or re.search(keep, f[0])]
    rows = []
    for fam, points in families:
        for count, warm, full, vs in points:
            t, e, m = measure(f"{tag}/{fam}/{count}".replace(" ", "_"), warm, full, vs, size_arg,
                              ref)
            rows.append((label, fam, count, t, e, m))
            print(f"  {fam:24s} {count:>10s}  {t:10.1f} ms  RMSE {e:.4g}  mean x{m:.3f}",
                  flush=True)
    paper_t, paper_e = rows[0][3], rows[0][4]
    table = [f"\n{label} ({size_px}x{size_px}; reference: final.yaml's Scatter, {passes} passes; "
             f"{seeds} seeds per point; GPU ms of Scatter plus the light cache's build)\n",
             "| variant | rays (primary/secondary) | GPU ms | time / paper's | RMSE | "
             "layer mean / reference's |",
             "| --- | --- | ---: | ---: | ---: | ---: |"]
    fams = {}
    for label_, fam, count, t, e, m in rows:
        fams.setdefault(fam, []).append((t, e))
        table.append(f"| {fam} | {count} | {t:.0f} | {t / paper_t:.3f} | {e:.4f} | {m:.3f} |")
    table += ["", "From err² = bias² + c/time fitted to each variant's points (one point: "
              "bias 0, the Monte Carlo law):", "",
              "| variant | bias | time at the paper's error | speed-up | RMSE in the paper's time |",
              "| --- | ---: | ---: | ---: | ---: |"]
    for fam, pts in fams.items():
        b2, c = fit(pts)
        at_err = c / (paper_e ** 2 - b2) if paper_e ** 2 > b2 else float("inf")
        at_time = math.sqrt(b2 + c / paper_t)
        table.append(f"| {fam} | {math.sqrt(b2):.4f} | "
                     f"{'never' if math.isinf(at_err) else f'{at_err:.0f} ms'} | "
                     f"{'-' if math.isinf(at_err) else f'{paper_t / at_err:.1f}x'} | "
                     f"{at_time:.4f} |")
    ff_t, ff_e = rows[-1][3], rows[-1][4]
    verdict = ("meets" if ff_t <= paper_t / 10 and ff_e <= paper_e else "misses")
    table.append(f"\nfinal-fast.yaml {verdict} the target: {ff_t / paper_t:.3f} of the paper's "
                 f"time (target <= 0.1), RMSE {ff_e:.4f} against the paper's {paper_e:.4f}.")
    return rows, "\n".join(table)

all_rows, tables = [], []
scenes = opt("--scenes", "mri,ct").split(",")
if "mri" in scenes:
    r, t = scene("MRI head", "graphs/final.yaml", size, False)
    all_rows += r
    tables.append(t)
ct = "scripts/bench/ct_final.yaml"
ct_rel = re.search(r"path: ([^,}\s]+)", open(ct).read()).group(1)
ct_data = os.path.abspath(opt("--ct-data", os.path.join(os.path.dirname(ct), ct_rel)))
if "ct" not in scenes:
    pass
elif os.path.exists(ct_data):
    r, t = scene("CT head", ct, ct_size, True, ct_data)
    all_rows += r
    tables.append(t)
else:
    tables.append(f"\n(CT head: {ct_data} not found, skipped; --ct-data FILE)")

with open(os.path.join(out, "results.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["scene", "variant", "rays", "gpu_ms", "rmse", "mean_ratio"])
    w.writerows(all_rows)
md = "\n".join(tables) + "\n"
open(os.path.join(out, "table.md"), "w").write(md)
print(md)

# The plot: error against time, log-log, a curve per variant and scene.
# gnuplot reads its own copy, tab-separated: it does not honour CSV quotes, and variant names
# hold commas ("MIS, 2 secondary").
with open(os.path.join(out, "plot.tsv"), "w") as f:
    for r in all_rows:
        f.write("\t".join(str(x) for x in r) + "\n")
gp = [f"set terminal pngcairo size 1400,700 font ',10'",
      f"set output '{out}/tradeoff.png'", "set datafile separator tab", "set logscale xy",
      "set xlabel 'GPU ms (Scatter + light cache build)'",
      "set ylabel 'Scatter RMSE against final.yaml converged'", "set grid",
      "set key outside right Left reverse font ',9'",
      "set title 'Scatter at a tenth of its cost: error against time'"]
plots = []
for sc in sorted({r[0] for r in all_rows}):
    for fam in dict.fromkeys(r[1] for r in all_rows if r[0] == sc):
        plots.append(f"'{out}/plot.tsv' using (strcol(1) eq '{sc}' && strcol(2) eq '{fam}' ? "
                     f"$4 : 1/0):5 with linespoints title '{sc}: {fam}'")
gp.append("plot " + ", ".join(plots))
open(os.path.join(out, "tradeoff.gp"), "w").write("\n".join(gp) + "\n")
if subprocess.run(["gnuplot", os.path.join(out, "tradeoff.gp")]).returncode == 0:
    print(f"wrote {out}/results.csv, table.md, tradeoff.png")
PY
