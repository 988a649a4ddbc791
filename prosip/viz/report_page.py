"""The report page (``results/<ds>/report/index.html``): one static HTML file that a user reads
first to see whether the workflow worked.

It opens with how many paths met every target of the validation, the targets themselves (read
from :mod:`prosip.sim.report`, the code that decides them) and the measured ranges, the paths
that failed and those mostly extrapolated; then a summary of ProSIP against the baselines on
every path (from the generalization table), the dataset's summary, the report's tables (each
main table narrow enough for a 1,280 px screen, with the CSV file cell for cell in a collapsed
``<details>``), the figures in the sections they belong to, and per recording the command that
opens it in the Rerun viewer, beside a picture of its path where one is given. Images are
embedded, so the page is one file that opens from disk without a server and without scripts.
"""

from __future__ import annotations

import base64
import html
import math
import re
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from prosip.model.methods.registry import held_out_methods
from prosip.sim.report import FORCE_LIMIT, FORCE_TARGETS, TARGETS
from prosip.tables.metadata import MOSTLY_EXTRAPOLATED

__all__ = [
    "RecordingLink",
    "ReportFigure",
    "ReportTable",
    "dataset_summary",
    "figure_caption",
    "report_page",
    "table_caption",
    "targets_text",
]

_TABLES = {
    "model_evaluation": (
        "Model evaluation",
        "Leave-one-trial-out on the training object (paper V): every method is trained on all "
        "other trials and predicts the held-out trial's xi from its features alone, as on a new "
        "path. The log-likelihood is the mean log-density of the held-out trial's true xi (the "
        "same 6 numbers a point for every method, the same points) under the method's "
        "predicted Gaussian [nats/point, higher is better]; it rewards a spread that fits the "
        "errors as much as small errors: kernel regression's and the constant's spread is that "
        "of the training samples around them, ProSIP's and the time-indexed ProMP's that of a "
        "new demonstration from their sub-models (the ProMP predicts from the normalised time "
        "alone, so a trial faster or slower than the others is scored against another part of "
        "the edge). The held-out trial's neighbours wiped the same edge, so methods that copy "
        "nearby training samples (kernel regression, the constant) do well here; how the "
        "methods do on new paths is the generalization's. Position error: root mean square "
        "length of the error of d [mm]; rotation error: twice the root mean square length of "
        "the error of q's vector part, in degrees (the rotation angle, for small errors); best "
        "of each series in bold.",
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

_METHOD_LABELS = {
    "prosip": "ProSIP",
    "promp_time": "ProMP (time-indexed)",
    "kernel_regression": "kernel regression",
    "constant": "constant",
}
"""How the page names the methods of the comparison (others by their registry name)."""
_SUMMARY_METRICS = (
    ("pos_err_median_mm", "position error, median [mm]"),
    ("rot_err_median_deg", "rotation error, median [deg]"),
    ("force_err_median_n", "force error, median [N]"),
)
"""The generalization columns the summary compares, method by method."""
_VALIDATION_SHOWN = (
    ("contact_fraction", "contact [%]", 100.0),
    ("mean_force_n", "mean force [N]", 1.0),
    ("force_err_median_n", "force error median [N]", 1.0),
    ("tracking_err_mm", "tracking [mm]", 1.0),
    ("band_cleaned_fraction", "band cleaned [%]", 100.0),
    ("sponge_band_cleaned_fraction", "sponge-wide band cleaned [%]", 100.0),
    ("wiping_speed_mps", "wiping speed [m/s]", 1.0),
    ("out_of_range", "outside training range [%]", 100.0),
)
"""The validation columns of the main validation table: column, heading, display factor."""
_MEASURED = (
    ("contact_fraction", "contact", 100.0, "%"),
    ("mean_force_n", "mean normal force", 1.0, "N"),
    ("force_err_median_n", "force error median", 1.0, "N"),
    ("tracking_err_mm", "tracking", 1.0, "mm"),
    ("sponge_band_cleaned_fraction", "sponge-wide band cleaned", 100.0, "%"),
    ("wiping_speed_mps", "wiping speed", 1.0, "m/s"),
)
"""The validation columns whose range over the paths the headline gives."""
_TARGET_LABELS = {
    "contact_fraction": "contact",
    "band_cleaned_fraction": "target band cleaned",
    "sponge_band_cleaned_fraction": "sponge-wide band cleaned",
}

_STYLE = """
body { font-family: system-ui, sans-serif; margin: 2rem auto; max-width: 78rem; padding: 0 1rem;
       color: #1d1d1f; line-height: 1.45; }
h1 { margin-bottom: 0.2rem; } h2 { margin-top: 2.2rem; border-bottom: 1px solid #ddd; }
nav a { margin-right: 1rem; } .caption { color: #555; max-width: 60rem; }
.scroll { overflow-x: auto; }
table { border-collapse: collapse; font-size: 0.85rem; margin: 0.6rem 0 1rem; }
th, td { border: 1px solid #d7d7db; padding: 0.2rem 0.4rem; }
th { background: #f2f2f5; position: sticky; top: 0; } td { white-space: nowrap; }
td.number { text-align: right; font-variant-numeric: tabular-nums; }
td.wrap { white-space: normal; min-width: 14rem; max-width: 26rem; font-size: 0.8rem; }
td.name { white-space: normal; min-width: 7rem; }
thead th { font-size: 0.8rem; }
table.full th, table.full td { white-space: nowrap; }
tr:nth-child(even) td { background: #fafafa; }
td.warn, tr:nth-child(even) td.warn { background: #fdecea; }
code { background: #f2f2f5; padding: 0.1rem 0.3rem; border-radius: 3px; }
figure { margin: 1rem 0 2rem; } figure img { max-width: 100%; border: 1px solid #ddd; }
details { margin: 0.4rem 0 1rem; } summary { cursor: pointer; color: #335; }
.glance { font-size: 1.05rem; background: #f4f8f4; border-left: 4px solid #4a9a4a;
          padding: 0.3rem 0.8rem; max-width: 64rem; }
.glance p { margin: 0.4rem 0; } .glance .measured { font-size: 0.95rem; color: #333; }
.glance .failed, .glance .extrapolated { color: #8a1c12; }
.cards { display: grid; grid-template-columns: repeat(auto-fill, minmax(22rem, 1fr));
         gap: 1rem; }
.card { margin: 0; border: 1px solid #ddd; padding: 0.5rem; }
.card img { width: 100%; border: none; } .card code { overflow-wrap: anywhere; }
.card .nopicture { color: #8a1c12; padding: 2rem 0; text-align: center; background: #fafafa; }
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
    """A recording: what it shows, the command that opens it (empty: there is no recording of
    the path, only its picture), its size [bytes], the ``(object, path)`` it is of (None for
    the demonstrations) and that path's picture (PNG file content; None: none was found)."""

    label: str
    command: str
    size: int
    path: tuple[str, str] | None = None
    picture: bytes | None = None


@dataclass(frozen=True)
class _Cell:
    """A cell of a main table: its text, whether it is its row's best, whether it warns,
    whether it is a long text or a path's name (either may wrap)."""

    text: str
    best: bool = False
    warn: bool = False
    wrap: bool = False
    name: bool = False


def table_caption(key: str) -> tuple[str, str]:
    """The title and caption of a report table by its file's stem (e.g. ``validation``)."""
    return _TABLES.get(key, (key.replace("_", " ").capitalize(), ""))


def figure_caption(key: str) -> tuple[str, str, str]:
    """The title, caption and section of a report figure by its file's stem (e.g.
    ``dataset``); an unknown figure goes in the section ``figures``."""
    return _FIGURES.get(key, (key.replace("_", " ").capitalize(), "", "figures"))


def targets_text(force: bool) -> str:
    """Every target of the validation, with its number, as :mod:`prosip.sim.report` decides
    them; ``force``: with those of a run whose trajectory asks for a force."""
    parts = [f"{_TARGET_LABELS.get(k, k)} ≥ {100 * v:g} %" for k, v in TARGETS.items()]
    if force:
        goal = FORCE_TARGETS
        parts += [
            f"mean normal force ≥ {goal['least_mean_force_n']:g} N",
            f"force along the path within {100 * goal['person_force_rel']:g} % of the person's",
            f"force error median ≤ {goal['force_err_median_n']:g} N or "
            f"{goal['force_err_median_pct']:g} %",
            f"touchdown overshoot ≤ {goal['touchdown_overshoot_pct']:g} %",
            f"wiping speed ≥ {goal['least_wiping_speed_mps']:g} m/s",
        ]
    parts += [
        f"never above {FORCE_LIMIT:g} N",
        "no collision of the mounting plate or the links, no link inside the object, no "
        "contact outside the sponge's commanded face",
        "every joint and TCP limit kept (peak / limit ≤ 1)",
        f"at most {100 * MOSTLY_EXTRAPOLATED:g} % of the path outside the training range",
    ]
    return ", ".join(parts)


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
    *,
    pictures: bool = False,
    models_from: str = "",
) -> str:
    """The page, as HTML text.

    Args:
        name: the dataset's name.
        summary: the dataset's summary (:func:`dataset_summary`); None when the run's models
            were not trained on this dataset's demonstrations.
        tables: the report's tables, in order.
        figures: the report's figures, in order.
        recordings: the recordings, in order.
        pictures: show every recording as a card with its path's picture ("no picture" where
            it has none) rather than as a table.
        models_from: where the models came from, when not from this dataset's demonstrations.
    """
    by_key = {t.key: t for t in tables}
    sections: dict[str, tuple[str, list[str]]] = {}
    if "generalization" in by_key:
        sections["summary"] = (
            "ProSIP against the baselines",
            [_summary_html(by_key["generalization"].cells)],
        )
    if summary is not None:
        sections["dataset"] = ("Dataset", [_table_html(summary)])
    for table in tables:
        sections[table.key] = (table.title, [_caption(table.caption), *_section_tables(table)])
    for figure in figures:
        title = "Dataset" if figure.section == "dataset" else figure.section.capitalize()
        sections.setdefault(figure.section, (title, []))[1].append(_figure_html(figure))
    if recordings:
        sections["recordings"] = ("Recordings", [_recordings_html(recordings, pictures)])
    nav = " ".join(f'<a href="#{_id(k)}">{html.escape(t)}</a>' for k, (t, _) in sections.items())
    body = "\n".join(
        f'<section id="{_id(key)}">\n<h2>{html.escape(title)}</h2>\n{"".join(parts)}\n</section>'
        for key, (title, parts) in sections.items()
    )
    validation = by_key.get("validation")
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
<p class="caption">{_intro(name, summary is not None, set(by_key), models_from)}</p>
{glance}
<nav>{nav}</nav>
{body}
</body>
</html>
"""


def _intro(name: str, demonstrations: bool, tables: set[str], models_from: str) -> str:
    """What the page shows of the dataset, and, with models from elsewhere, what it lacks."""
    shown = []
    if "generalization" in tables:
        shown.append("their errors against the demonstrator's true motion")
    if "validation" in tables:
        shown.append("their simulated execution")
    rest = "".join(f", {s}" for s in shown)
    code = f"<code>{html.escape(name)}</code>"
    numbers = " Each section's numbers are those of the files in this folder."
    if demonstrations:
        return (
            f"What the workflow made of dataset {code}: the demonstrations, the learned model, "
            f"the motions generated on new paths{rest}.{numbers}"
        )
    source = (
        f"The models of this run came from {html.escape(models_from)}"
        if models_from
        else "The models of this run were not trained on this dataset's demonstrations"
    )
    evaluation = "" if "model_evaluation" in tables else " and no leave-one-trial-out evaluation"
    return (
        f"{source}: this page therefore has no demonstrations of dataset {code}, no summary of "
        f"them{evaluation}; it shows the motions those models generated on the dataset's "
        f"paths{rest}.{numbers}"
    )


# ----------------------------------------------------------------------------- the headline


def _glance(validation: pd.DataFrame) -> str:
    """How many paths met every target of the validation (and the targets), the measured
    ranges, the paths that failed, those mostly extrapolated, and the targets most missed."""
    if "shortfall" not in validation or validation.empty:
        return ""
    failed = _failures(validation)
    ran = validation[failed == ""]
    met = int((ran["shortfall"] == "").sum())
    force = "force_reference_mean_n" in ran and bool(
        (_numbers(ran, "force_reference_mean_n") > 0).any()
    )
    lines = [
        f"<p><b>{met} of {len(validation)}</b> simulated paths meet every target of the "
        f'<a href="#validation">validation</a>: {html.escape(targets_text(force))}.</p>'
    ]
    lines += [
        f'<p class="failed">failed: {html.escape(_where(validation, i))}: {html.escape(error)}</p>'
        for i, error in failed.items()
        if error
    ]
    measured = _measured(ran)
    if measured:
        lines.append(
            f'<p class="measured">Measured on the {len(ran)} simulated paths: {measured}.</p>'
        )
    outside = _numbers(ran, "out_of_range")
    mostly = [
        f"{_where(validation, i)} ({100 * value:.0f} %)"
        for i, value in outside.items()
        if value > MOSTLY_EXTRAPOLATED
    ]
    if mostly:
        lines.append(
            '<p class="extrapolated">Mostly outside the training range (the motion is the '
            f"model extrapolating): {html.escape(', '.join(mostly))}.</p>"
        )
    missed = _missed(ran)
    if missed:
        counts = ", ".join(f"{key} ({n} of {len(ran)})" for key, n in missed.most_common())
        lines.append(f"<p>Missed: {html.escape(counts)}.</p>")
        each = "".join(
            f"<br>{html.escape(_where(validation, i) + ': ' + text)}"
            for i, text in ran["shortfall"].items()
            if text
        )
        lines.append(
            f"<details><summary>What each path missed</summary><p>{each[4:]}</p></details>"
        )
    return f'<div class="glance">{"".join(lines)}</div>'


def _failures(validation: pd.DataFrame) -> pd.Series:
    """Each row's failure (the one-line error of its robot stage), empty where it ran."""
    if "failure" not in validation:
        return pd.Series("", index=validation.index)
    failure = validation["failure"].fillna("").astype(str).str.strip()
    return failure.where(~failure.str.lower().isin(["nan", "none"]), "")


def _where(table: pd.DataFrame, index: object) -> str:
    if {"object", "path"} <= set(table.columns):
        return f"{table.at[index, 'object']!s} / {table.at[index, 'path']!s}"
    return f"row {index}"


def _numbers(table: pd.DataFrame, column: str) -> pd.Series:
    if column not in table:
        return pd.Series(np.nan, index=table.index)
    return pd.to_numeric(table[column], errors="coerce")


def _measured(ran: pd.DataFrame) -> str:
    """The range over the paths of each measured quantity of :data:`_MEASURED`."""
    parts = []
    for column, label, factor, unit in _MEASURED:
        values = _numbers(ran, column).dropna() * factor
        if values.empty:
            continue
        low, high = _number(values.min()), _number(values.max())
        parts.append(f"{label} {low if low == high else f'{low}-{high}'} {unit}")
    return ", ".join(parts)


def _missed(ran: pd.DataFrame) -> Counter[str]:
    """How many paths missed each target, by the shortfall's name of it."""
    counts: Counter[str] = Counter()
    for text in ran["shortfall"]:
        keys = {_target_of(item, ran.columns) for item in text.split("; ") if item}
        counts.update(k for k in keys if k)
    return counts


def _target_of(item: str, columns: pd.Index) -> str:
    """The target a shortfall item names: its first word where that is a column, else its
    words up to the first number; "" for a remark on the item before it."""
    if item.startswith("the person's"):
        return ""
    first = item.split(" ", 1)[0]
    if first in columns:
        return first
    words = re.split(r"\s\d", item, maxsplit=1)[0].strip()
    return words if len(words) >= 8 else " ".join(item.split(" ")[:3])


# ----------------------------------------------------------------------------- the tables


def _summary_html(generalization: pd.DataFrame) -> str:
    """ProSIP's default motion against the baselines, a row per path: the median errors of
    :data:`_SUMMARY_METRICS`, the best of each row in bold; the paths mostly extrapolated in
    a second table."""
    table = generalization
    needed = {"object", "path", "method"}
    if not needed <= set(table.columns):
        return _caption("The generalization table lacks object, path or method columns.")
    present = set(table["method"])
    methods = [m.name for m in held_out_methods() if m.name in present]
    metrics = [
        (column, label)
        for column, label in _SUMMARY_METRICS
        if column in table and _numbers(table[table["method"].isin(methods)], column).notna().any()
    ]
    inside: list[list[_Cell]] = []
    outside: list[list[_Cell]] = []
    for (obj, path), rows in table.groupby(["object", "path"], sort=False):
        by_method = rows.set_index("method")
        row = [_Cell(f"{obj} / {path}", name=True)]
        for column, _ in metrics:
            values = pd.to_numeric(by_method[column].reindex(methods), errors="coerce").to_numpy(
                dtype=float
            )
            best = np.nanmin(values) if np.isfinite(values).any() else math.nan
            row += [_Cell(_number(v), best=bool(v == best)) for v in values]
        fraction = _extrapolated_fraction(rows)
        if fraction > MOSTLY_EXTRAPOLATED:
            outside.append([*row, _Cell(f"{100 * fraction:.0f}", warn=True)])
        else:
            inside.append(row)
    labels = [_METHOD_LABELS.get(m, m) for m in methods]
    groups = [("path", 1)] + [(label, len(methods)) for _, label in metrics]
    header = [groups, [(label, 1) for _ in metrics for label in labels]]
    main = _caption(
        "The motion each method generates on every new path against the demonstrator's true "
        "motion, the median error over the path; ProSIP is the default motion (the one the "
        "robot executed), the best of each error in bold. The full table with every ProSIP "
        "variant, the 95th percentiles and the smoothness is the generalization's."
    ) + (_rows_html(header, inside) if inside else _caption("No path lies within the range."))
    if not outside:
        return main
    header_out = [[*groups, ("outside training range [%]", 1)], header[1]]
    return (
        main
        + _caption(
            f"Paths mostly outside the training range (more than "
            f"{100 * MOSTLY_EXTRAPOLATED:g} % of the default motion's path outside the range "
            "of every sub-model it uses): every method extrapolates here and no method can "
            "know the truth; the errors say how far each guess fell from this demonstrator, "
            "not which method is right."
        )
        + _rows_html(header_out, outside, key="extrapolated")
    )


def _extrapolated_fraction(rows: pd.DataFrame) -> float:
    """The share of a path outside the training range of the default ProSIP motion, 1 where
    the table only says it is extrapolated, 0 where it says nothing."""
    default = rows[rows["method"] == "prosip"]
    if len(default) and "out_of_range" in rows:
        fraction = pd.to_numeric(default["out_of_range"], errors="coerce").iloc[0]
        if pd.notna(fraction):
            return float(fraction)
    if "extrapolated" in rows and rows["extrapolated"].astype(str).str.lower().eq("true").any():
        return 1.0
    return 0.0


def _section_tables(table: ReportTable) -> list[str]:
    """A report table's main table, narrow enough for the page, and its CSV file cell for
    cell in a collapsed ``<details>``; an unknown table is shown as its CSV has it."""
    full = _table_html(table.cells, full=True)
    main = {"model_evaluation": _evaluation_html, "validation": _validation_html}.get(table.key)
    if table.key == "generalization":
        main = None
    elif main is None:
        return [full]
    shown = main(table.cells) if main is not None else ""
    return [shown, f"<details><summary>All columns of {table.key}.csv</summary>{full}</details>"]


def _evaluation_html(cells: pd.DataFrame) -> str:
    """The model evaluation in mm and degrees, the best of each series in bold."""
    if not {"method", "series", "log_lik"} <= set(cells.columns):
        return ""
    shown: dict[str, pd.Series] = {"log-likelihood [nats/point]": _numbers(cells, "log_lik")}
    if "rmse_d" in cells:
        shown["position error [mm]"] = 1e3 * math.sqrt(3) * _numbers(cells, "rmse_d")
    if "rmse_q" in cells:
        vector = np.clip(math.sqrt(3) * _numbers(cells, "rmse_q"), 0.0, 1.0)
        shown["rotation error [deg]"] = np.rad2deg(2 * np.arcsin(vector))
    if "rmse_f_n" in cells and _numbers(cells, "rmse_f_n").notna().any():
        shown["force error [N]"] = _numbers(cells, "rmse_f_n")
    frame = pd.DataFrame(shown)
    best = pd.DataFrame(False, index=frame.index, columns=frame.columns)
    for _, rows in cells.groupby("series", sort=False):
        part = frame.loc[rows.index]
        for column in frame.columns:
            target = part[column].max() if column.startswith("log") else part[column].min()
            best.loc[rows.index, column] = part[column] == target
    counts = [c for c in ("n_trials", "n_points") if c in cells]
    values, flags = frame.to_numpy(dtype=float), best.to_numpy(dtype=bool)
    rows_out = [
        [
            _Cell(_METHOD_LABELS.get(str(cells.at[i, "method"]), str(cells.at[i, "method"]))),
            _Cell(str(cells.at[i, "series"])),
            *(_Cell(str(cells.at[i, c])) for c in counts),
            *(_Cell(_number(v), best=f) for v, f in zip(values[k], flags[k], strict=True)),
        ]
        for k, i in enumerate(cells.index)
    ]
    names = ["method", "series", *(c.removeprefix("n_") for c in counts), *frame.columns]
    return _rows_html([[(n, 1) for n in names]], rows_out)


def _validation_html(cells: pd.DataFrame) -> str:
    """The validation's main columns, a row per path: failed paths say their error, paths
    mostly outside the training range say so, every path what it missed."""
    failed = _failures(cells)
    shown = [(c, label, f) for c, label, f in _VALIDATION_SHOWN if c in cells]
    rows = []
    for i in cells.index:
        row = [_Cell(_where(cells, i), name=True)]
        for column, _, factor in shown:
            value = _numbers(cells, column)[i] * factor
            warn = column == "out_of_range" and value > 100 * MOSTLY_EXTRAPOLATED
            text = _number(value) + (" (extrapolated)" if warn else "")
            row.append(_Cell("" if failed[i] else text, warn=warn))
        if failed[i]:
            result = _Cell(f"failed: {failed[i]}", warn=True, wrap=True)
        elif "shortfall" in cells:
            missed = str(cells.at[i, "shortfall"])
            result = _Cell(missed or "every target met", wrap=True)
        else:
            result = _Cell("")
        rows.append([*row, result])
    header = [[("path", 1), *((label, 1) for _, label, _ in shown), ("missed", 1)]]
    return _rows_html(header, rows)


def _number(value: float) -> str:
    """A number to three significant digits, without an exponent; empty for NaN."""
    if not np.isfinite(value):
        return ""
    if abs(value) >= 1000:
        return f"{value:.0f}"
    return f"{value:.3g}" if abs(value) >= 1e-3 or value == 0 else f"{value:.2e}"


def _rows_html(
    header: Sequence[Sequence[tuple[str, int]]], rows: Sequence[Sequence[_Cell]], key: str = ""
) -> str:
    """A main table: heading rows of ``(text, columns spanned)`` (a heading of the first row
    that spans one column spans every heading row), then rows of cells."""
    lines = []
    for k, line in enumerate(header):
        cells = []
        for text, span in line:
            spans = f' colspan="{span}"' if span > 1 else ""
            if k == 0 and span == 1 and len(header) > 1:
                spans = f' rowspan="{len(header)}"'
            cells.append(f"<th{spans}>{html.escape(text)}</th>")
        lines.append(f"<tr>{''.join(cells)}</tr>")
    body = "\n".join("<tr>" + "".join(map(_main_cell, row)) + "</tr>" for row in rows)
    attribute = f' class="{key}"' if key else ""
    return (
        f"<table{attribute}>\n<thead>{''.join(lines)}</thead>\n<tbody>\n{body}\n</tbody>\n</table>"
    )


def _main_cell(cell: _Cell) -> str:
    classes = [
        name
        for name, on in (
            ("number", bool(_NUMBER.match(cell.text))),
            ("warn", cell.warn),
            ("wrap", cell.wrap),
            ("name", cell.name),
        )
        if on
    ]
    text = f"<b>{html.escape(cell.text)}</b>" if cell.best else html.escape(cell.text)
    return f'<td class="{" ".join(classes)}">{text}</td>' if classes else f"<td>{text}</td>"


def _id(key: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", key.lower()).strip("-")


def _caption(text: str) -> str:
    return f'<p class="caption">{html.escape(text)}</p>\n' if text else ""


def _table_html(cells: pd.DataFrame, code: Sequence[str] = (), full: bool = False) -> str:
    """A table of string cells, numbers right-aligned, the columns ``code`` as code; a
    ``full`` table (a CSV file's every column) scrolls within its box."""
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in cells.columns)
    rows = [
        "<tr>"
        + "".join(_cell(str(v), c in code) for c, v in zip(cells.columns, values, strict=True))
        + "</tr>"
        for values in cells.itertuples(index=False)
    ]
    body = "\n".join(rows)
    table = '<table class="full">' if full else "<table>"
    return (
        f'<div class="scroll">{table}\n<thead><tr>{head}</tr></thead>\n<tbody>\n{body}\n'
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


# ----------------------------------------------------------------------------- the recordings


def _recordings_html(recordings: Sequence[RecordingLink], pictures: bool) -> str:
    intro = _caption(
        "Each recording opens in the Rerun viewer, which comes with prosip (.venv/bin/rerun): "
        "run the command from the workflow's folder. Every recording has a default layout; "
        "the time panel plays the trajectory's time t or the path position s."
    )
    if pictures:
        return intro + '<div class="cards">' + "".join(map(_card, recordings)) + "</div>"
    cells = pd.DataFrame(
        {
            "recording": [r.label + ("" if r.command else " (no recording)") for r in recordings],
            "command": [r.command for r in recordings],
            "size [MB]": [f"{r.size / 1e6:.1f}" if r.command else "" for r in recordings],
        }
    )
    return intro + _table_html(cells, code=["command"])


def _card(recording: RecordingLink) -> str:
    """A recording with its path's picture ("no picture" where none was found)."""
    label = html.escape(recording.label)
    if recording.picture is not None:
        data = base64.b64encode(recording.picture).decode("ascii")
        picture = f'<img src="data:image/png;base64,{data}" alt="{label}">'
    elif recording.path is not None:
        picture = '<p class="nopicture">no picture</p>'
    else:
        picture = ""
    command = (
        f"<code>{html.escape(recording.command)}</code> ({recording.size / 1e6:.1f} MB)"
        if recording.command
        else "no recording"
    )
    caption = f"<figcaption><b>{label}</b><br>{command}</figcaption>"
    return f'<figure class="card">{picture}{caption}</figure>'
