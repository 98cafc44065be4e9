#!/usr/bin/env python3
"""The depth benchmark's figure and table: products and wall time per solve against the pile's
rows, per scheme and state, log-log, from the Google Benchmark JSON of

    grt-bench-contacts --contact-depth 25,50,100,200,400,800 --benchmark_filter=ContactDepth \\
        --benchmark_out=depth.json --benchmark_out_format=json

Usage: contact_depth_figure.py depth.json [-o docs/figures/contact_depth.png]
Prints the table (Markdown) on stdout; rows ContactDepth/<scheme>/<state>/<rows>."""

import argparse
import json
import sys

from grt_plots import plt, save

MARKERS = {"rest": "o", "landing": "s"}


def read_rows(path):
    """{(scheme, state): [(rows, products, ms, converged, residual_d, error_d)]} sorted by rows."""
    try:
        with open(path) as f:
            runs = json.load(f)["benchmarks"]
    except (OSError, ValueError, KeyError) as error:
        sys.exit(f"error: {path}: not a Google Benchmark JSON file ({error})")
    series = {}
    for run in runs:
        parts = run["name"].split("/")
        if parts[0] != "ContactDepth" or "products" not in run:
            continue
        scheme, state = parts[1], parts[2]
        ms = run["real_time"] * {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[run["time_unit"]]
        series.setdefault((scheme, state), []).append(
            (int(run["rows"]), run["products"], ms, bool(run["converged"]), run["residual_d"],
             run.get("error_d", float("nan"))))
    if not series:
        sys.exit(f"error: {path}: no ContactDepth rows (run grt-bench-contacts with --contact-depth)")
    return {key: sorted(rows) for key, rows in series.items()}


def print_table(series):
    print("| scheme | state | rows | products | ms per solve | converged | residual (d̄) | error (d̄) |")
    print("|---|---|---|---|---|---|---|---|")
    for (scheme, state), rows in sorted(series.items()):
        for r, products, ms, converged, residual, error in rows:
            print(f"| {scheme} | {state} | {r} | {products:.0f} | {ms:.1f} | {'yes' if converged else 'no'} | "
                  f"{residual:.2e} | {error:.2e} |")


def plot(series, out):
    fig, (ax_products, ax_time) = plt.subplots(1, 2, figsize=(10, 4.2))
    schemes = sorted({scheme for scheme, _ in series})
    colours = {s: f"C{k}" for k, s in enumerate(schemes)}
    for (scheme, state), rows in sorted(series.items()):
        r = [row[0] for row in rows]
        style = dict(color=colours[scheme], marker=MARKERS.get(state, "^"), label=f"{scheme}, {state}",
                     linestyle="-" if state == "rest" else "--")
        ax_products.plot(r, [row[1] for row in rows], **style)
        ax_time.plot(r, [row[2] for row in rows], **style)
        for row in rows:
            if not row[3]:  # stopped at its cap: an open marker
                ax_products.plot(row[0], row[1], marker="x", color="k")
    for ax, label in ((ax_products, "products (applications of D)"), (ax_time, "wall time per solve (ms)")):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("rows of the pile (64 d̄ wide)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    ax_products.legend(fontsize=7)
    fig.suptitle("Contact solve to 1e-5 d̄, by depth of the pile (x: stopped at its cap)", fontsize=10)
    fig.tight_layout()
    save(fig, out)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("json", help="Google Benchmark JSON output of grt-bench-contacts --contact-depth")
    parser.add_argument("-o", "--output", default="contact_depth.png", help="figure file (PNG)")
    args = parser.parse_args()
    series = read_rows(args.json)
    print_table(series)
    plot(series, args.output)


if __name__ == "__main__":
    main()
