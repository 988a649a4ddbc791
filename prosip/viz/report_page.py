"""The report page (``results/<ds>/report/index.html``): one static HTML file that a user reads
first to see whether the workflow worked.

It holds, after a line on how many paths met every target of the validation, the dataset's
summary, the report's tables (model evaluation, generalization, validation) cell for cell as
their CSV files have them, the figures in the sections they belong to (embedded, so the page
is one file that opens from disk without a server and without scripts), and per recording the
command that opens it in the Rerun viewer.
"""

from __future__ import annotations

import base64
import html
import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

__all__ = [
    "RecordingLink",
    "ReportFigure",
    "ReportTable",
    "dataset_summary",
    "figure_caption",
    "report_page",
    "table_caption",
]

_TABLES = {
    "model_evaluation": (
        "Model evaluation",
        "Leave-one-trial-out on the training set (paper V): ProSIP against a time-indexed "
        "ProMP, a kernel regression and the constant motion (its series' mean xi); "
        "log-likelihood and RMSE of xi (position d [m], rotation q [-]) per series.",
    ),
    "generalization": (
        "Generalization",
        "Every method on every new path against the demonstrator's true motion (paper VI-B): "
        "position [mm] and rotation [deg] errors, median and 95th percentile, and the "
        "smoothness of the motion. Rows marked extrapolated lie mostly outside the training "
        "range, where no method can know the truth.",
    ),
    "validation": (
        "Validation in simulation",
        "Every planned path run in MuJoCo (paper VI-B.3): fraction of the path in contact, "
        "normal force [N], collisions of the mounting plate and the links, TCP tracking "
        "[mm], contacts of the sponge outside its commanded face, cleaned area [m^2] (where the "
        "pad pressed) and cleaned fraction of the target band and of the band as wide as the "
        "sponge, the share of the path outside the training range, and the peak / limit ratio "
        "of every limit of the plan.",
    ),
}
_FIGURES = {
    "dataset": (
        "The dataset (cf. paper Fig. 5)",
        "Contact paths from above and from the side, pressing depth against curvature, and "
        "the rotation about the normal along the path; colours are series.",
        "dataset",
    ),
    "motion_xi": (
        "Generated motions (cf. paper Fig. 7)",
        "The tool pose in the contact frame along the training edge, on the original and the "
        "twisted sink (mean and one standard deviation).",
        "generalization",
    ),
    "motion_weights": (
        "Sub-model weights (cf. paper Fig. 8)",
        "The weight of every sub-model along the path in the aggregation of Eq. 12.",
        "generalization",
    ),
}
"""Title, caption and section of each known figure."""
_NUMBER = re.compile(r"^-?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$|^(nan|inf|-inf)$", re.IGNORECASE)

_STYLE = """
body { font-family: system-ui, sans-serif; margin: 2rem auto; max-width: 78rem; padding: 0 1rem;
       color: #1d1d1f; line-height: 1.45; }
h1 { margin-bottom: 0.2rem; } h2 { margin-top: 2.2rem; border-bottom: 1px solid #ddd; }
nav a { margin-right: 1rem; } .caption { color: #555; max-width: 60rem; }
.scroll { overflow-x: auto; }
table { border-collapse: collapse; font-size: 0.85rem; margin: 0.6rem 0 1rem; }
th, td { border: 1px solid #d7d7db; padding: 0.2rem 0.5rem; white-space: nowrap; }
th { background: #f2f2f5; position: sticky; top: 0; } td.number { text-align: right;
     font-variant-numeric: tabular-nums; }
tr:nth-child(even) td { background: #fafafa; }
code { background: #f2f2f5; padding: 0.1rem 0.3rem; border-radius: 3px; }
figure { margin: 1rem 0 2rem; } figure img { max-width: 100%; border: 1px solid #ddd; }
.glance { font-size: 1.05rem; background: #f4f8f4; border-left: 4px solid #4a9a4a;
          padding: 0.5rem 0.8rem; max-width: 60rem; }
"""


@dataclass(frozen=True)
class ReportTable:
    """A table of the page: its title, caption and cells (strings, shown as they are)."""

    key: str
    title: str
    caption: str
    cells: pd.DataFrame


@dataclass(frozen=True)
class ReportFigure:
    """A figure of the page: its title, caption, the section it goes in (a table's key,
    ``dataset``, or another name for a section of its own) and PNG file content."""

    key: str
    title: str
    caption: str
    section: str
    png: bytes


@dataclass(frozen=True)
class RecordingLink:
    """A recording: what it shows, the command that opens it, and its size [bytes]."""

    label: str
    command: str
    size: int


def table_caption(key: str) -> tuple[str, str]:
    """The title and caption of a report table by its file's stem (e.g. ``validation``)."""
    return _TABLES.get(key, (key.replace("_", " ").capitalize(), ""))


def figure_caption(key: str) -> tuple[str, str, str]:
    """The title, caption and section of a report figure by its file's stem (e.g.
    ``dataset``); an unknown figure goes in the section ``figures``."""
    return _FIGURES.get(key, (key.replace("_", " ").capitalize(), "", "figures"))


def dataset_summary(features: pd.DataFrame) -> pd.DataFrame:
    """One row per series of a features table (``series``, ``trial``, ``object``): its object,
    trials, interaction samples and normal force (what the models learn of it), and a row of
    totals; cells as strings."""
    rows = [
        {
            "series": str(name),
            "object": ", ".join(sorted(map(str, group["object"].unique()))),
            "trials": str(group["trial"].nunique()),
            "interaction samples": f"{len(group)}",
            "normal force": _force_cell(group),
        }
        for name, group in features.groupby("series", sort=True)
    ]
    trials = features.groupby(["series", "trial"]).ngroups
    rows.append(
        {
            "series": "all",
            "object": ", ".join(sorted(map(str, features["object"].unique()))),
            "trials": str(trials),
            "interaction samples": f"{len(features)}",
            "normal force": _force_cell(features),
        }
    )
    return pd.DataFrame(rows)


def _force_cell(rows: pd.DataFrame) -> str:
    """The median and 5-95 % range of the rows' normal force, or why there is none."""
    if "f_n" not in rows:
        return "not learned: no force/torque exports"
    force = rows["f_n"].to_numpy(dtype=float)
    low, median, high = np.percentile(force, [5, 50, 95])
    return f"{median:.1f} N ({low:.1f}-{high:.1f} N)"


def report_page(
    name: str,
    summary: pd.DataFrame | None,
    tables: Sequence[ReportTable],
    figures: Sequence[ReportFigure],
    recordings: Sequence[RecordingLink],
) -> str:
    """The page, as HTML text.

    Args:
        name: the dataset's name.
        summary: the dataset's summary (:func:`dataset_summary`); None when the run trained on
            another dataset's demonstrations.
        tables: the report's tables, in order.
        figures: the report's figures, in order.
        recordings: the recordings, in order.
    """
    sections: dict[str, tuple[str, list[str]]] = {}
    if summary is not None:
        sections["dataset"] = ("Dataset", [_table_html(summary)])
    for table in tables:
        sections[table.key] = (table.title, [_caption(table.caption), _table_html(table.cells)])
    for figure in figures:
        title = "Dataset" if figure.section == "dataset" else figure.section.capitalize()
        sections.setdefault(figure.section, (title, []))[1].append(_figure_html(figure))
    if recordings:
        sections["recordings"] = ("Recordings", [_recordings_html(recordings)])
    nav = " ".join(f'<a href="#{_id(k)}">{html.escape(t)}</a>' for k, (t, _) in sections.items())
    body = "\n".join(
        f'<section id="{_id(key)}">\n<h2>{html.escape(title)}</h2>\n{"".join(parts)}\n</section>'
        for key, (title, parts) in sections.items()
    )
    validation = next((t for t in tables if t.key == "validation"), None)
    glance = _glance(validation.cells) if validation is not None else ""
    title = f"prosip results: {name}"
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{html.escape(title)}</title>
<style>{_STYLE}</style>
</head>
<body>
<h1>{html.escape(title)}</h1>
<p class="caption">What the workflow made of dataset <code>{html.escape(name)}</code>: the
demonstrations, the learned model, the motions generated on new paths and their simulated
execution. Each section's numbers are those of the files in this folder.</p>
{glance}
<nav>{nav}</nav>
{body}
</body>
</html>
"""


def _glance(validation: pd.DataFrame) -> str:
    """How many paths met every target of the validation, and what the others missed."""
    if "shortfall" not in validation or validation.empty:
        return ""
    missed = validation[validation["shortfall"] != ""]
    met = len(validation) - len(missed)
    lines = [
        f"<b>{met} of {len(validation)}</b> simulated paths meet every target of the "
        '<a href="#validation">validation</a>.'
    ]
    named = {"object", "path"} <= set(validation.columns)
    for _, row in missed.iterrows():
        where = f"{row['object']} / {row['path']}: " if named else ""
        lines.append(f"<br>{html.escape(where + row['shortfall'])}")
    return f'<p class="glance">{"".join(lines)}</p>'


def _id(key: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", key.lower()).strip("-")


def _caption(text: str) -> str:
    return f'<p class="caption">{html.escape(text)}</p>\n' if text else ""


def _table_html(cells: pd.DataFrame, code: Sequence[str] = ()) -> str:
    """A table of string cells, numbers right-aligned, the columns ``code`` as code."""
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in cells.columns)
    rows = [
        "<tr>"
        + "".join(_cell(str(v), c in code) for c, v in zip(cells.columns, values, strict=True))
        + "</tr>"
        for values in cells.itertuples(index=False)
    ]
    body = "\n".join(rows)
    return (
        f'<div class="scroll"><table>\n<thead><tr>{head}</tr></thead>\n<tbody>\n{body}\n'
        "</tbody>\n</table></div>"
    )


def _cell(value: str, code: bool) -> str:
    text = html.escape(value)
    if code:
        return f"<td><code>{text}</code></td>"
    return f'<td class="number">{text}</td>' if _NUMBER.match(value) else f"<td>{text}</td>"


def _figure_html(figure: ReportFigure) -> str:
    data = base64.b64encode(figure.png).decode("ascii")
    title, caption = html.escape(figure.title), html.escape(figure.caption)
    return (
        f'<figure id="{_id(figure.key)}"><img src="data:image/png;base64,{data}" alt="{title}">'
        f'<figcaption class="caption"><b>{title}.</b> {caption}</figcaption></figure>'
    )


def _recordings_html(recordings: Sequence[RecordingLink]) -> str:
    intro = _caption(
        "Each recording opens in the Rerun viewer, which comes with prosip (.venv/bin/rerun): "
        "run the command from the workflow's folder. Every recording has a default layout; "
        "the time panel plays the trajectory's time t or the path position s."
    )
    cells = pd.DataFrame(
        {
            "recording": [r.label for r in recordings],
            "command": [r.command for r in recordings],
            "size [MB]": [f"{r.size / 1e6:.1f}" for r in recordings],
        }
    )
    return intro + _table_html(cells, code=["command"])
