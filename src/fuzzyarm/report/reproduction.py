"""The one reproduction document: ``report.html`` (self-contained, printable) and ``report.md``.

Rendered from saved results only — the summary of :func:`fuzzyarm.experiments.reproduce.
reproduce` and each study folder's documents and figures — so ``fuzzyarm reproduce
--render-only`` rebuilds the same document without recomputing. The first screen says what
was reproduced (claims per study, time, machine, versions); then, per study, every claim
with the report's statement, ours, the verdict and what it depends on, the study's own
tables (the report's beside ours) and its figures, each with the command that regenerates it.

One builder (:func:`build`) turns the summary into a list of blocks (headings, paragraphs,
tables, failures, the studies' Markdown documents, figures); two small renderers write them
as Markdown (:func:`to_markdown`) and HTML (:func:`to_html`).
"""

from __future__ import annotations

import base64
import html
import re
from collections.abc import Sequence
from dataclasses import dataclass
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
TITLE = "fuzzyarm: reproducing the SM² report"


# ---- the document model --------------------------------------------------------------------
@dataclass(frozen=True)
class Span:
    """Inline text: ``style`` "" (plain), "code", "em" or "strong"; ``link`` an anchor in
    the document (without ``#``)."""

    text: str
    style: str = ""
    link: str = ""


@dataclass(frozen=True)
class Heading:
    level: int
    text: str
    anchor: str = ""


@dataclass(frozen=True)
class Paragraph:
    """Spans; ``style`` "meta" (secondary) or "failed" (a warning)."""

    spans: tuple[Span, ...]
    style: str = ""


@dataclass(frozen=True)
class Cell:
    """Spans; ``style`` "n" (a number) or "verdict"."""

    spans: tuple[Span, ...]
    style: str = ""


@dataclass(frozen=True)
class Table:
    """A header, rows of cells and per row an optional ``row_styles`` entry ("yes"/"no");
    ``style`` "counts" or "claims"."""

    head: tuple[str, ...]
    rows: tuple[tuple[Cell, ...], ...]
    row_styles: tuple[str, ...] = ()
    style: str = ""


@dataclass(frozen=True)
class Failure:
    """A study that failed: its error and traceback."""

    error: str
    traceback: str


@dataclass(frozen=True)
class Markdown:
    """A study's own Markdown document (its headings already demoted)."""

    text: str


@dataclass(frozen=True)
class Figure:
    """A PNG ``path`` (embedded in HTML), ``link`` its path relative to the output folder
    (Markdown) and a caption."""

    path: Path
    link: str
    caption: tuple[Span, ...]


Block = Heading | Paragraph | Table | Failure | Markdown | Figure


def _plain(text: object) -> Cell:
    return Cell((Span(str(text)),))


# ---- the builder ---------------------------------------------------------------------------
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


def _read(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except OSError as exc:
        return f"*(missing document {path.name}: {exc.strerror})*"


def _headline(summary: dict) -> str:
    ok = sum(_counts(s)[0] for s in summary["studies"].values())
    n = sum(_counts(s)[1] for s in summary["studies"].values())
    quick = " (quick configuration: shorter runs, fewer trajectories)" if summary["quick"] else ""
    return (f"{ok} of {n} verdicts reproduce the report, across "
            f"{len(summary['studies'])} studies in {summary['seconds']:.0f} s{quick}. Some claims "
            "are judged under more than one parameter set (named in brackets). Each row gives "
            "the report's statement, what this run measured, the verdict and, where it does "
            "not hold, what it depends on.")


def _machine_line(summary: dict) -> str:
    m = summary["machine"]
    versions = ", ".join(f"{k} {v}" for k, v in m.items()
                         if k not in ("platform", "processor", "cpus", "python"))
    return (f"{summary['date']} · {m['cpus']} CPUs ({m['processor']}, {m['platform']}) · "
            f"Python {m['python']} · {versions}")


def _overview(summary: dict) -> Table:
    rows = []
    for name, study in summary["studies"].items():
        ok, n = _counts(study)
        status = study["status"] + (" (reused)" if study.get("cached") else "")
        rows.append((Cell((Span(name, link=name),)), _plain(study["title"]),
                     Cell((Span(f"{ok} / {n}" if n else "—"),), "n"), _plain(status),
                     Cell((Span(f"{study['seconds']:.1f} s"),), "n")))
    return Table(("study", "", "claims reproduced", "status", "time"), tuple(rows),
                 style="counts")


def _claim_table(claims: Sequence[Claim]) -> Table:
    rows, styles = [], []
    for k, c in enumerate(claims, 1):
        verdict = Span("yes") if c.reproduced else Span("no", "strong")
        rows.append((_plain(k), _plain(c.text), _plain(c.measured), Cell((verdict,), "verdict"),
                     _plain("" if c.reproduced else c.depends_on)))
        styles.append("yes" if c.reproduced else "no")
    return Table(("#", "the report says", "this run", "reproduced", "depends on"), tuple(rows),
                 tuple(styles), style="claims")


def _study(out: Path, name: str, study: dict) -> list[Block]:
    blocks: list[Block] = [
        Heading(2, study["title"], anchor=name),
        Paragraph((Span("Regenerate alone: "), Span(study["command"], "code")), "meta")]
    if study["status"] != "ok":
        return [*blocks, Failure(study["error"], study.get("traceback", ""))]
    claims = _claims(study)
    if claims:
        ok = sum(c.reproduced for c in claims)
        blocks += [Paragraph((Span(f"{ok} of {len(claims)} claims reproduced."),)),
                   _claim_table(claims)]
    folder = out / name
    for doc in study.get("documents", []):
        blocks += [Paragraph((Span(doc["file"], "em"), Span(" — regenerate: "),
                              Span(doc["command"], "code")), "meta"),
                   Markdown(_demote(_read(folder / doc["file"]), 2))]
    for fig in study.get("figures", []):
        blocks.append(Figure(folder / fig["file"], (Path(name) / fig["file"]).as_posix(),
                             (Span(fig["file"], "em"), Span(" — "),
                              Span(fig["command"], "code"))))
    return blocks


def build(out: str | Path, summary: dict) -> list[Block]:
    """The document of a reproduction's ``summary`` (figures and documents read from
    ``out``): the overview, then every study."""
    out = Path(out)
    blocks: list[Block] = [Heading(1, TITLE), Paragraph((Span(_headline(summary)),)),
                           _overview(summary),
                           Paragraph((Span(f"Run: {_machine_line(summary)}"),), "meta")]
    if summary.get("failed"):
        blocks.append(Paragraph((Span(f"Failed: {', '.join(summary['failed'])} (see their "
                                      "sections; the other studies completed)."),), "failed"))
    for name, study in summary["studies"].items():
        blocks += _study(out, name, study)
    return blocks


# ---- Markdown ------------------------------------------------------------------------------
_MD_STYLE = {"": "{}", "code": "`{}`", "em": "*{}*", "strong": "**{}**"}


def _md_spans(spans: Sequence[Span], cell: bool = False) -> str:
    out = []
    for s in spans:
        text = s.text.replace("|", "\\|").replace("\n", " ") if cell else s.text
        text = _MD_STYLE[s.style].format(text)
        out.append(f"[{text}](#{s.link})" if s.link else text)
    return "".join(out)


def _md_block(block: Block) -> list[str]:
    if isinstance(block, Heading):
        anchor = [f'<a id="{block.anchor}"></a>', ""] if block.anchor else []
        return [*anchor, f"{'#' * block.level} {block.text}"]
    if isinstance(block, Paragraph):
        return [_md_spans(block.spans)]
    if isinstance(block, Table):
        return ["| " + " | ".join(block.head) + " |", "|" + "---|" * len(block.head),
                *("| " + " | ".join(_md_spans(c.spans, cell=True) for c in row) + " |"
                  for row in block.rows)]
    if isinstance(block, Failure):
        return [f"**This study failed:** {block.error}", "", "```", block.traceback.rstrip(),
                "```"]
    if isinstance(block, Markdown):
        return [block.text]
    return [f"![{block.path.name}]({block.link})", "", _md_spans(block.caption)]


def to_markdown(blocks: Sequence[Block]) -> str:
    """``report.md``: figures linked (paths relative to the output folder)."""
    return "\n\n".join("\n".join(_md_block(b)) for b in blocks) + "\n"


# ---- HTML ----------------------------------------------------------------------------------
_HTML_TAG = {"code": "code", "em": "em", "strong": "strong"}


def _html_spans(spans: Sequence[Span]) -> str:
    out = []
    for s in spans:
        text = html.escape(s.text)
        if s.style:
            text = f"<{_HTML_TAG[s.style]}>{text}</{_HTML_TAG[s.style]}>"
        out.append(f"<a href='#{html.escape(s.link)}'>{text}</a>" if s.link else text)
    return "".join(out)


def _class(style: str) -> str:
    return f" class='{style}'" if style else ""


def _md_to_html(text: str) -> str:
    from markdown_it import MarkdownIt

    return MarkdownIt("commonmark", {"html": False}).enable("table").render(text)


def _image(path: Path) -> str:
    try:
        data = base64.b64encode(path.read_bytes()).decode("ascii")
    except OSError as exc:
        return f"<p class='failed'>missing figure {html.escape(path.name)}: {exc.strerror}</p>"
    return f"<img alt='{html.escape(path.name)}' src='data:image/png;base64,{data}'>"


def _html_block(block: Block) -> str:
    e = html.escape
    if isinstance(block, Heading):
        anchor = f" id='{e(block.anchor)}'" if block.anchor else ""
        return f"<h{block.level}{anchor}>{e(block.text)}</h{block.level}>"
    if isinstance(block, Paragraph):
        return f"<p{_class(block.style)}>{_html_spans(block.spans)}</p>"
    if isinstance(block, Table):
        head = "".join(f"<th>{e(h)}</th>" for h in block.head)
        rows = [f"<tr{_class(block.row_styles[i] if block.row_styles else '')}>"
                + "".join(f"<td{_class(c.style)}>{_html_spans(c.spans)}</td>" for c in row)
                + "</tr>" for i, row in enumerate(block.rows)]
        return f"<table{_class(block.style)}><tr>{head}</tr>" + "".join(rows) + "</table>"
    if isinstance(block, Failure):
        return (f"<div class='failed'><b>This study failed:</b> {e(block.error)}"
                f"<pre>{e(block.traceback)}</pre></div>")
    if isinstance(block, Markdown):
        return _md_to_html(block.text)
    return f"<figure>{_image(block.path)}<figcaption>{_html_spans(block.caption)}</figcaption>" \
           "</figure>"


def to_html(blocks: Sequence[Block]) -> str:
    """``report.html``: one self-contained page (figures embedded, no network)."""
    return ("<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
            "<meta name='viewport' content='width=device-width, initial-scale=1'>"
            f"<title>fuzzyarm reproduction</title><style>{CSS}</style></head><body>\n"
            + "\n".join(_html_block(b) for b in blocks) + "\n</body></html>\n")


def write_documents(out: str | Path, summary: dict) -> list[Path]:
    """Write ``report.html`` and ``report.md`` into ``out`` (atomically), both from one
    :func:`build`."""
    from fuzzyarm.infra.files import atomic_write

    out = Path(out)
    blocks = build(out, summary)
    return [atomic_write(out / "report.html", to_html(blocks)),
            atomic_write(out / "report.md", to_markdown(blocks))]
