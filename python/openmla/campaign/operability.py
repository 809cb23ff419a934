"""Operability tables of a campaign (docs/campaign.md): for each arm, heading, planner, reference
and joints, the Hs x period tables of the connection success rate over the seeds, the median
time to connect, the p95 pursuit error and the share of the pursuit with every joint target
within its limits; the limiting Hs per period (the operability envelope); SVG heat maps and an
HTML report. Everything is derived from DIR/results.jsonl alone.
"""
import html
import json
import os
import statistics

from .runner import RESULTS, read_results

METRICS = (
    # key, title, unit, scale for display, format
    ("success_rate", "connection success rate over the seeds", "", 1.0, "{:.0%}"),
    ("time_to_connect_median_s", "median time to connect (from the start of the run)", "s", 1.0,
     "{:.0f}"),
    ("pursuit_error_p95_median_m", "p95 pursuit error (median over the seeds)", "mm", 1e3,
     "{:.1f}"),
    ("target_within_limits_mean", "share of the pursuit with every joint target within its limits",
     "", 1.0, "{:.0%}"),
)
GROUP_KEYS = ("arm", "heading_deg", "planner", "reference", "joints")


def _cell(rows, threshold):
    ok = [r for r in rows if r["status"] == "ok"]
    connected = [r for r in ok if r["metrics"]["connected"]]
    times = [r["metrics"]["time_to_connect_s"] for r in connected]
    p95 = [r["metrics"]["pursuit_error_p95_m"] for r in ok
           if r["metrics"]["pursuit_error_p95_m"] is not None]
    within = [r["metrics"]["target_within_limits_fraction"] for r in ok
              if r["metrics"]["target_within_limits_fraction"] is not None]
    rate = len(connected) / len(ok) if ok else None
    # Runs where the arm touched what it must not (clearance below zero), connected or not.
    contacts = sum(1 for r in ok if (r["metrics"].get("clearance_min_m") is not None
                                     and r["metrics"]["clearance_min_m"] < 0.0))
    return {
        "seeds": len(rows),
        "failed_runs": len(rows) - len(ok),
        "connected": len(connected),
        "contacts": contacts,
        "success_rate": rate,
        "operable": rate is not None and rate >= threshold,
        "time_to_connect_median_s": statistics.median(times) if times else None,
        "pursuit_error_p95_median_m": statistics.median(p95) if p95 else None,
        "target_within_limits_mean": statistics.fmean(within) if within else None,
    }


def tables(rows, threshold=0.8):
    """The operability tables of result rows (a list of dicts), one entry per group."""
    groups = {}
    for r in rows:
        p = r["params"]
        key = tuple(p[k] for k in GROUP_KEYS)
        groups.setdefault(key, []).append(r)
    out = []
    for key in sorted(groups, key=lambda k: tuple(str(x) if isinstance(x, str) else f"{x:012.4f}" for x in k)):
        g = groups[key]
        hs = sorted({r["params"]["hs_m"] for r in g})
        periods = sorted({r["params"]["period_s"] for r in g})
        cells = {}
        for h in hs:
            for t in periods:
                sel = [r for r in g if r["params"]["hs_m"] == h and r["params"]["period_s"] == t]
                cells[(h, t)] = _cell(sel, threshold) if sel else None
        limiting = {}
        for t in periods:
            best = None
            for h in hs:  # the envelope: every Hs up to it operable
                c = cells[(h, t)]
                if c is None or not c["operable"]:
                    break
                best = h
            limiting[t] = best
        out.append({"group": dict(zip(GROUP_KEYS, key)), "hs_m": hs, "period_s": periods,
                    "cells": cells, "limiting_hs_m": limiting, "threshold": threshold})
    return out


def _color(v):
    # 0 -> red, 0.5 -> yellow, 1 -> green.
    v = min(max(v, 0.0), 1.0)
    r = 215 if v < 0.5 else int(215 - (v - 0.5) * 2 * 170)
    g = int(48 + v * 2 * 150) if v < 0.5 else 198
    return f"rgb({r},{g},80)"


def heat_map_svg(table, metric):
    """An SVG heat map of one metric over Hs (rows, bottom up) x period (columns), with the
    limiting Hs of each period outlined."""
    key, title, unit, scale, fmt = next(m for m in METRICS if m[0] == metric)
    hs, periods = table["hs_m"], table["period_s"]
    cw, ch, left, top = 64, 28, 70, 48
    width, height = left + cw * len(periods) + 20, top + ch * len(hs) + 50
    values = [c[key] for c in table["cells"].values() if c is not None and c[key] is not None]
    lo, hi = (min(values), max(values)) if values else (0.0, 1.0)
    g = table["group"]
    caption = (f"{g['arm']}, heading {g['heading_deg']:g} deg, {g['planner']} / {g['reference']}, "
               f"{g['joints']} joints")
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
             f'font-family="sans-serif" font-size="11">',
             f'<text x="{left}" y="16" font-size="13">{html.escape(title)}'
             f'{" [" + unit + "]" if unit else ""}</text>',
             f'<text x="{left}" y="32">{html.escape(caption)}</text>']
    for i, h in enumerate(hs):
        y = top + ch * (len(hs) - 1 - i)
        parts.append(f'<text x="{left - 6}" y="{y + ch / 2 + 4}" text-anchor="end">{h:g}</text>')
        for j, t in enumerate(periods):
            x = left + cw * j
            c = table["cells"][(h, t)]
            v = None if c is None else c[key]
            if v is None:
                fill, label = "#dddddd", "-"
            else:
                # Success and the share within limits: higher is better; time and error: lower.
                if key in ("success_rate", "target_within_limits_mean"):
                    u = v
                else:
                    u = 1.0 - ((v - lo) / (hi - lo) if hi > lo else 0.0)
                fill, label = _color(u), fmt.format(v * scale)
            parts.append(f'<rect x="{x}" y="{y}" width="{cw}" height="{ch}" fill="{fill}" '
                         f'stroke="white"/>')
            parts.append(f'<text x="{x + cw / 2}" y="{y + ch / 2 + 4}" text-anchor="middle">'
                         f'{html.escape(label)}</text>')
    for j, t in enumerate(periods):
        x = left + cw * j
        parts.append(f'<text x="{x + cw / 2}" y="{top + ch * len(hs) + 16}" '
                     f'text-anchor="middle">{t:g}</text>')
        lim = table["limiting_hs_m"][t]
        if lim is not None:
            i = hs.index(lim)
            y = top + ch * (len(hs) - 1 - i)
            parts.append(f'<line x1="{x}" y1="{y}" x2="{x + cw}" y2="{y}" stroke="black" '
                         f'stroke-width="3"/>')
    parts.append(f'<text x="{left + cw * len(periods) / 2}" y="{top + ch * len(hs) + 34}" '
                 f'text-anchor="middle">period [s]; rows Hs [m]; black bar: limiting Hs '
                 f'(success &gt;= {table["threshold"]:.0%})</text>')
    parts.append(f'<text x="14" y="{top + ch * len(hs) / 2}" transform="rotate(-90 14 '
                 f'{top + ch * len(hs) / 2})" text-anchor="middle">Hs [m]</text>')
    parts.append("</svg>")
    return "\n".join(parts)


def _slug(group):
    return (f"{group['arm']}_dir{group['heading_deg']:g}_{group['planner']}_"
            f"{group['reference']}_{group['joints']}").replace("-", "m").replace(".", "p")


def _json_ready(table):
    t = dict(table)
    t["cells"] = [dict(c, hs_m=h, period_s=p) for (h, p), c in table["cells"].items()
                  if c is not None]
    t["limiting_hs_m"] = [{"period_s": p, "hs_m": h} for p, h in table["limiting_hs_m"].items()]
    return t


def _markdown(table):
    g = table["group"]
    lines = [f"### {g['arm']}, heading {g['heading_deg']:g} deg, {g['planner']} / "
             f"{g['reference']}, {g['joints']} joints", ""]
    for key, title, unit, scale, fmt in METRICS:
        lines.append(f"{title}{' [' + unit + ']' if unit else ''}:")
        lines.append("")
        lines.append("| Hs [m] \\ period [s] | " + " | ".join(f"{t:g}" for t in table["period_s"]) + " |")
        lines.append("|---" * (len(table["period_s"]) + 1) + "|")
        for h in table["hs_m"]:
            cells = []
            for t in table["period_s"]:
                c = table["cells"][(h, t)]
                v = None if c is None else c[key]
                cells.append("-" if v is None else fmt.format(v * scale))
            lines.append(f"| {h:g} | " + " | ".join(cells) + " |")
        lines.append("")
    lim = ", ".join(f"{t:g} s: {'none' if h is None else f'{h:g} m'}"
                    for t, h in table["limiting_hs_m"].items())
    lines.append(f"limiting Hs per period (success >= {table['threshold']:.0%} up to it): {lim}")
    lines.append("")
    return "\n".join(lines)


def write_operability(campaign_dir, threshold=0.8, stream=None):
    """Writes DIR/operability/: operability.json, operability.md, one SVG heat map per group and
    metric, and report.html (the tables and maps inline). Returns the written paths."""
    results = os.path.join(campaign_dir, RESULTS)
    if not os.path.isfile(results):
        raise ValueError(f"{campaign_dir}: no {RESULTS} (run `mla campaign run` first)")
    if not 0.0 < threshold <= 1.0:
        raise ValueError(f"--success-threshold {threshold!r}: expected a value in (0, 1]")
    rows = list(read_results(results).values())
    if not rows:
        raise ValueError(f"{results}: no result rows")
    out_dir = os.path.join(campaign_dir, "operability")
    os.makedirs(out_dir, exist_ok=True)
    ts = tables(rows, threshold)
    written = []
    body = [f"<h1>Operability: {html.escape(os.path.basename(os.path.abspath(campaign_dir)))}</h1>",
            f"<p>{len(rows)} cases; a cell is operable when at least {threshold:.0%} of its "
            "seeds connect; the limiting Hs of a period is the largest Hs up to which every "
            "cell is operable.</p>"]
    for t in ts:
        slug = _slug(t["group"])
        body.append(f"<h2>{html.escape(_markdown(t).splitlines()[0][4:])}</h2>")
        lim = ", ".join(f"{p:g} s: {'none' if h is None else f'{h:g} m'}"
                        for p, h in t["limiting_hs_m"].items())
        body.append(f"<p>Limiting Hs per period: {html.escape(lim)}</p>")
        for key, *_ in METRICS:
            svg = heat_map_svg(t, key)
            path = os.path.join(out_dir, f"{slug}_{key}.svg")
            with open(path, "w", encoding="utf-8") as f:
                f.write(svg)
            written.append(path)
            body.append(f"<figure>{svg}</figure>")
    with open(os.path.join(out_dir, "operability.json"), "w", encoding="utf-8") as f:
        json.dump([_json_ready(t) for t in ts], f, indent=1)
    with open(os.path.join(out_dir, "operability.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(_markdown(t) for t in ts))
    page = ("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Operability</title>"
            "<style>body{font-family:sans-serif;max-width:1100px;margin:auto}figure{display:"
            "inline-block;margin:6px}</style></head><body>\n" + "\n".join(body) +
            "\n</body></html>\n")
    with open(os.path.join(out_dir, "report.html"), "w", encoding="utf-8") as f:
        f.write(page)
    written += [os.path.join(out_dir, n) for n in ("operability.json", "operability.md", "report.html")]
    if stream is not None:
        for t in ts:
            g = t["group"]
            lim = ", ".join(f"{p:g} s: {'none' if h is None else f'{h:g} m'}"
                            for p, h in t["limiting_hs_m"].items())
            print(f"{g['arm']} heading {g['heading_deg']:g} deg {g['planner']}/{g['reference']} "
                  f"{g['joints']}: limiting Hs per period: {lim}", file=stream)
        for p in written:
            print(p, file=stream)
    return written
