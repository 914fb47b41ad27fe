"""The one reproduction document: ``report.html`` (self-contained, printable) and ``report.md``.

Rendered from saved results only — the summary of :func:`fuzzyarm.experiments.reproduce.
reproduce` and each study folder's documents and figures — so ``fuzzyarm reproduce
--render-only`` rebuilds the same document without recomputing. The first screen says what
was reproduced (claims per study, time, machine, versions); then, per study, every claim
with the report's statement, ours, the verdict and what it depends on, the study's own
tables (the report's beside ours) and its figures, each with the command that regenerates it.
"""

from __future__ import annotations

import base64
import html
import re
from pathlib import Path

from fuzzyarm.experiments.results import Claim, claims_from_json

CSS = """
body{font:15px/1.45 system-ui,-apple-system,"Segoe UI",sans-serif;max-width:72rem;margin:0 auto;
padding:1.5rem;color:#1d232a}
h1{font-size:1.7rem;margin:.2rem 0 .6rem}h2{margin-top:2.4rem;border-bottom:2px solid #d0d7de;
padding-bottom:.2rem}h3,h4,h5{margin-top:1.4rem}
table{border-collapse:collapse;margin:.6rem 0 1rem;font-size:.86rem;display:block;overflow-x:auto}
th,td{border:1px solid #d0d7de;padding:.25rem .45rem;vertical-align:top;text-align:left}
th{background:#f3f5f7}tr.no td.verdict{color:#b42318;font-weight:600}
tr.yes td.verdict{color:#1a7f37;font-weight:600}
.counts td.n{text-align:right;font-variant-numeric:tabular-nums}
.failed{background:#fff1f0;border:1px solid #f5b5ae;padding:.6rem .8rem;border-radius:4px}
pre{background:#f6f8fa;padding:.5rem;overflow-x:auto;font-size:.8rem}
code{background:#f3f5f7;padding:0 .2rem;border-radius:3px;font-size:.85em}
figure{margin:1rem 0;break-inside:avoid}figure img{max-width:100%;height:auto;
border:1px solid #e5e8eb}figcaption{font-size:.82rem;color:#57606a}
.meta{color:#57606a;font-size:.9rem}
@media print{body{max-width:none;padding:0}h2{break-before:page}a{color:inherit}}
"""


def _claims(study: dict) -> tuple[Claim, ...]:
    return claims_from_json(study.get("claims", {}))


def _counts(study: dict) -> tuple[int, int]:
    claims = _claims(study)
    return sum(c.reproduced for c in claims), len(claims)


def _demote(text: str, levels: int) -> str:
    """Markdown headings ``levels`` deeper (outside fenced code)."""
    out, fenced = [], False
    for line in text.splitlines():
        if line.startswith("```"):
            fenced = not fenced
        if not fenced and re.match(r"#{1,6} ", line):
            line = "#" * levels + line
        out.append(line)
    return "\n".join(out)


def _verdict(ok: bool) -> str:
    return "yes" if ok else "no"


def _overview(summary: dict) -> list[tuple[str, str, str, str, str]]:
    rows = []
    for name, study in summary["studies"].items():
        ok, n = _counts(study)
        status = study["status"] + (" (reused)" if study.get("cached") else "")
        rows.append((name, study["title"], f"{ok} / {n}" if n else "—", status,
                     f"{study['seconds']:.1f} s"))
    return rows


def _machine_line(summary: dict) -> str:
    m = summary["machine"]
    versions = ", ".join(f"{k} {v}" for k, v in m.items()
                         if k not in ("platform", "processor", "cpus", "python"))
    return (f"{summary['date']} · {m['cpus']} CPUs ({m['processor']}, {m['platform']}) · "
            f"Python {m['python']} · {versions}")


def _headline(summary: dict) -> str:
    ok = sum(_counts(s)[0] for s in summary["studies"].values())
    n = sum(_counts(s)[1] for s in summary["studies"].values())
    quick = " (quick configuration: shorter runs, fewer trajectories)" if summary["quick"] else ""
    return (f"{ok} of {n} verdicts reproduce the report, across "
            f"{len(summary['studies'])} studies in {summary['seconds']:.0f} s{quick}. Some claims "
            "are judged under more than one parameter set (named in brackets). Each row gives "
            "the report's statement, what this run measured, the verdict and, where it does "
            "not hold, what it depends on.")


# ---- Markdown ------------------------------------------------------------------------------
def markdown(out: Path, summary: dict) -> str:
    """``report.md``: the document with figures linked (paths relative to ``out``)."""
    lines = ["# fuzzyarm: reproducing the SM² report", "", _headline(summary), "",
             "| study | | claims reproduced | status | time |", "|---|---|---|---|---|"]
    lines += [f"| [{r[0]}](#{r[0]}) | {r[1]} | {r[2]} | {r[3]} | {r[4]} |"
              for r in _overview(summary)]
    lines += ["", f"Run: {_machine_line(summary)}", ""]
    for name, study in summary["studies"].items():
        ok, n = _counts(study)
        lines += [f'<a id="{name}"></a>', "", f"## {study['title']}", "",
                  f"Regenerate alone: `{study['command']}`", ""]
        if study["status"] != "ok":
            lines += [f"**This study failed:** {study['error']}", "", "```",
                      study.get("traceback", "").rstrip(), "```", ""]
            continue
        if n:
            lines += [f"{ok} of {n} claims reproduced.", "",
                      "| # | the report says | this run | reproduced | depends on |",
                      "|---|---|---|---|---|"]
            for k, c in enumerate(_claims(study), 1):
                lines.append(f"| {k} | {_cell(c.text)} | {_cell(c.measured)} | "
                             f"{'yes' if c.reproduced else '**no**'} | "
                             f"{'' if c.reproduced else _cell(c.depends_on)} |")
            lines.append("")
        folder = out / name
        for doc in study.get("documents", []):
            lines += [f"*{doc['file']}* — `{doc['command']}`", "",
                      _demote(_read(folder / doc["file"]), 2), ""]
        for fig in study.get("figures", []):
            rel = Path(name) / fig["file"]
            lines += [f"![{fig['file']}]({rel.as_posix()})", "",
                      f"*{fig['file']}* — `{fig['command']}`", ""]
    return "\n".join(lines) + "\n"


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _read(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except OSError as exc:
        return f"*(missing document {path.name}: {exc.strerror})*"


# ---- HTML ----------------------------------------------------------------------------------
def _md_to_html(text: str) -> str:
    from markdown_it import MarkdownIt

    return MarkdownIt("commonmark", {"html": False}).enable("table").render(text)


def _image(path: Path) -> str:
    try:
        data = base64.b64encode(path.read_bytes()).decode("ascii")
    except OSError as exc:
        return f"<p class='failed'>missing figure {html.escape(path.name)}: {exc.strerror}</p>"
    return f"<img alt='{html.escape(path.name)}' src='data:image/png;base64,{data}'>"


def html_document(out: Path, summary: dict) -> str:
    """``report.html``: one self-contained page (figures embedded, no network)."""
    e = html.escape
    body = [f"<h1>fuzzyarm: reproducing the SM² report</h1><p>{e(_headline(summary))}</p>",
            "<table class='counts'><tr><th>study</th><th></th><th>claims reproduced</th>"
            "<th>status</th><th>time</th></tr>"]
    for name, title, counts, status, seconds in _overview(summary):
        body.append(f"<tr><td><a href='#{e(name)}'>{e(name)}</a></td><td>{e(title)}</td>"
                    f"<td class='n'>{e(counts)}</td><td>{e(status)}</td>"
                    f"<td class='n'>{e(seconds)}</td></tr>")
    body.append(f"</table><p class='meta'>Run: {e(_machine_line(summary))}</p>")
    if summary.get("failed"):
        body.append(f"<p class='failed'>Failed: {e(', '.join(summary['failed']))} "
                    "(see their sections; the other studies completed).</p>")
    for name, study in summary["studies"].items():
        ok, n = _counts(study)
        body.append(f"<h2 id='{e(name)}'>{e(study['title'])}</h2><p class='meta'>Regenerate "
                    f"alone: <code>{e(study['command'])}</code></p>")
        if study["status"] != "ok":
            body.append(f"<div class='failed'><b>This study failed:</b> {e(study['error'])}"
                        f"<pre>{e(study.get('traceback', ''))}</pre></div>")
            continue
        if n:
            body.append(f"<p>{ok} of {n} claims reproduced.</p><table class='claims'><tr>"
                        "<th>#</th><th>the report says</th><th>this run</th>"
                        "<th>reproduced</th><th>depends on</th></tr>")
            for k, c in enumerate(_claims(study), 1):
                mark = _verdict(c.reproduced)
                why = "" if c.reproduced else c.depends_on
                body.append(f"<tr class='{mark}'><td>{k}</td><td>{e(c.text)}</td>"
                            f"<td>{e(c.measured)}</td><td class='verdict'>{mark}</td>"
                            f"<td>{e(why)}</td></tr>")
            body.append("</table>")
        folder = out / name
        for doc in study.get("documents", []):
            body.append(f"<p class='meta'>{e(doc['file'])} — regenerate: "
                        f"<code>{e(doc['command'])}</code></p>")
            body.append(_md_to_html(_demote(_read(folder / doc["file"]), 2)))
        for fig in study.get("figures", []):
            body.append(f"<figure>{_image(folder / fig['file'])}<figcaption>"
                        f"{e(fig['file'])} — <code>{e(fig['command'])}</code></figcaption>"
                        "</figure>")
    return ("<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
            "<meta name='viewport' content='width=device-width, initial-scale=1'>"
            f"<title>fuzzyarm reproduction</title><style>{CSS}</style></head><body>\n"
            + "\n".join(body) + "\n</body></html>\n")


def write_documents(out: str | Path, summary: dict) -> list[Path]:
    """Write ``report.html`` and ``report.md`` into ``out`` (atomically)."""
    from fuzzyarm.infra.files import atomic_write

    out = Path(out)
    return [atomic_write(out / "report.html", html_document(out, summary)),
            atomic_write(out / "report.md", markdown(out, summary))]
