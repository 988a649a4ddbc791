"""The report page's HTML: tables cell for cell, figures embedded, the recordings' commands, no
script; and, in headless Chromium, a page that opens without a console problem (the check
itself catches a page that has one)."""

from __future__ import annotations

import base64
import io
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from prosip.viz.report_page import (
    RecordingLink,
    ReportFigure,
    ReportTable,
    dataset_summary,
    report_page,
    table_caption,
)
from tests.viz.chromium import chromium_or_skip, load_page

PNG = base64.b64decode(
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8BQDwAEhQGAhKmMIQAAAABJRU5ErkJggg=="
)
VALIDATION = """object,path,contact_fraction,mean_force_n,shortfall
sink_a,front_edge_ltr,1,0.9271,
sink_b,inner_rim,0.9812,1.514,<b>tool</b> & speed
"""


def _cells(text: str) -> pd.DataFrame:
    return pd.read_csv(io.StringIO(text), dtype=str, keep_default_na=False)


def _page() -> str:
    features = pd.DataFrame(
        {
            "series": ["ltr"] * 5 + ["rtl"] * 3,
            "trial": ["a", "a", "b", "b", "b", "c", "c", "c"],
            "object": "sink_a",
        }
    )
    return report_page(
        "demo",
        dataset_summary(features),
        [ReportTable("validation", *table_caption("validation"), _cells(VALIDATION))],
        [ReportFigure("dataset", "The dataset", "contact paths", "dataset", PNG)],
        [RecordingLink("sink_a / front_edge_ltr", "rerun results/demo/x.rrd", 12_700_000)],
    )


def test_the_dataset_summary_counts_trials_and_samples_per_series_and_in_all() -> None:
    features = pd.DataFrame(
        {"series": ["b", "a", "a", "b"], "trial": ["1", "1", "2", "1"], "object": "o"}
    )
    summary = dataset_summary(features)
    none = "not learned: no force/torque exports"
    assert summary.to_dict("records") == [
        {"series": "a", "object": "o", "trials": "2", "interaction samples": "2",
         "normal force": none},
        {"series": "b", "object": "o", "trials": "1", "interaction samples": "2",
         "normal force": none},
        {"series": "all", "object": "o", "trials": "3", "interaction samples": "4",
         "normal force": none},
    ]  # fmt: skip


def test_the_dataset_summary_gives_the_force_the_models_learn() -> None:
    features = pd.DataFrame(
        {"series": "a", "trial": ["1"] * 21, "object": "o", "f_n": np.linspace(10.0, 20.0, 21)}
    )
    assert dataset_summary(features)["normal force"].iloc[0] == "15.0 N (10.5-19.5 N)"


def test_table_cells_appear_as_the_csv_has_them_escaped_and_numbers_right_aligned() -> None:
    page = _page()
    assert '<td class="number">0.9271</td>' in page
    assert '<td class="number">1</td>' in page
    assert "<td>&lt;b&gt;tool&lt;/b&gt; &amp; speed</td>" in page
    assert "<b>tool</b>" not in page


def test_the_page_opens_with_how_many_paths_met_every_target_and_what_the_others_missed() -> None:
    page = _page()
    glance = page[page.index('<p class="glance">') : page.index("<nav>")]
    assert "<b>1 of 2</b> simulated paths meet every target" in glance
    assert "sink_b / inner_rim: &lt;b&gt;tool&lt;/b&gt; &amp; speed" in glance
    assert "front_edge_ltr" not in glance


def test_the_page_embeds_its_figures_names_its_recordings_and_runs_no_script() -> None:
    page = _page()
    assert f"data:image/png;base64,{base64.b64encode(PNG).decode()}" in page
    assert "<code>rerun results/demo/x.rrd</code>" in page and "12.7" in page
    assert "<script" not in page.lower()
    for section in ("dataset", "validation", "recordings"):
        assert f'<section id="{section}">' in page and f'href="#{section}"' in page


def test_the_page_opens_in_chromium_without_console_problems_and_shows_the_csv(
    tmp_path: Path,
) -> None:
    chromium = chromium_or_skip()
    page = tmp_path / "index.html"
    page.write_text(_page(), encoding="utf-8")
    loaded = load_page(chromium, page)
    assert loaded.problems == []
    validation = next(t for t in loaded.tables if t["section"] == "validation")
    expected = _cells(VALIDATION)
    assert validation["header"] == list(expected.columns)
    assert validation["rows"] == expected.to_numpy().tolist()


def test_the_chromium_check_catches_a_script_error_and_a_missing_image(tmp_path: Path) -> None:
    chromium = chromium_or_skip()
    page = tmp_path / "broken.html"
    page.write_text(
        '<!DOCTYPE html><html><body><img src="missing.png">'
        '<script>throw new Error("kaboom")</script></body></html>',
        encoding="utf-8",
    )
    problems = load_page(chromium, page).problems
    assert any("kaboom" in p for p in problems)
    assert any("missing.png" in p or "ERR_FILE_NOT_FOUND" in p for p in problems)


@pytest.mark.parametrize("key", ["model_evaluation", "generalization", "validation"])
def test_the_report_tables_have_a_title_and_a_caption(key: str) -> None:
    title, caption = table_caption(key)
    assert title and caption
