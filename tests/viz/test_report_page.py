"""The report page's HTML: a headline that names the validation's targets and the failed paths,
ProSIP against the baselines a row per path (the extrapolated paths apart), tables cell for cell,
figures and pictures embedded, the recordings' commands, no script; and, in headless Chromium, a
page that opens without a console problem (the check itself catches a page that has one) and
fits a 1,280 px screen."""

from __future__ import annotations

import base64
import io
import json
import re
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from prosip.sim.report import FORCE_TARGETS, TARGETS
from prosip.tables.metadata import MOSTLY_EXTRAPOLATED
from prosip.viz.report_page import (
    RecordingLink,
    ReportFigure,
    ReportTable,
    dataset_summary,
    report_page,
    table_caption,
)
from tests.viz.chromium import _DevTools, _page_session, chromium_or_skip, load_page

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
    glance = _glance(page)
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
    expected = _cells(VALIDATION)
    validation = next(
        t
        for t in loaded.tables
        if t["section"] == "validation" and t["header"] == list(expected.columns)
    )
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


def _glance(page: str) -> str:
    return page[page.index('<div class="glance">') : page.index("<nav>")]


def _tables(page: str, section: str) -> list[list[list[str]]]:
    """The body rows of every table of a section, each cell's inner HTML."""
    start = page.index(f'<section id="{section}">')
    part = page[start : page.index("</section>", start)]
    return [
        [cells for row in re.findall(r"<tr>(.*?)</tr>", t) if (cells := _row(row))]
        for t in part.split("<table")[1:]
    ]


def _row(row: str) -> list[str]:
    return re.findall(r"<td[^>]*>(.*?)</td>", row)


FORCED = """object,path,contact_fraction,mean_force_n,force_reference_mean_n,out_of_range,shortfall
sink_a,front_edge_ltr,0.9871,8.7,9.0,0,
sink_a,inner_rim,1,12.2,12.0,0.1,wiping_speed_mps 0.042 < 0.1
"""
METHODS = ["prosip", "prosip-object-paper", "promp_time", "kernel_regression", "constant"]


def _generalization() -> pd.DataFrame:
    """Two paths within the training range and one outside, every method a row; on the first
    path kernel regression has the least position error, on the second ProSIP."""
    rows = []
    paths = [
        ("sink_a", "front_edge_ltr", 0.0),
        ("sink_b", "inner_rim", 0.2),
        ("rabbit", "back", 1.0),
    ]
    for k, (obj, path, outside) in enumerate(paths):
        for m, method in enumerate(METHODS):
            position = {0: [0.5, 0.1, 0.6, 0.3, 0.9], 1: [0.2, 0.1, 0.7, 0.4, 0.8]}.get(
                k, [3.0, 3.0, 3.5, 2.5, 4.0]
            )[m]
            rows.append(
                {"object": obj, "path": path, "method": method, "out_of_range": outside,
                 "extrapolated": outside > MOSTLY_EXTRAPOLATED, "pos_err_median_mm": position,
                 "pos_err_p95_mm": 2 * position, "rot_err_median_deg": 1.0 + m,
                 "force_err_median_n": 0.3 + 0.1 * m}
            )  # fmt: skip
    return pd.DataFrame(rows).astype(str)


def _full_page(validation: str = FORCED, **kwargs: object) -> str:
    tables = [
        ReportTable("generalization", *table_caption("generalization"), _generalization()),
        ReportTable("validation", *table_caption("validation"), _cells(validation)),
    ]
    return report_page("demo", None, tables, [], [], **kwargs)  # type: ignore[arg-type]


def test_the_headline_names_every_target_with_the_number_the_validation_uses() -> None:
    glance = _glance(_full_page())
    assert "<b>1 of 2</b> simulated paths meet every target" in glance
    assert "contact ≥ 95 %" in glance
    for value in TARGETS.values():
        assert f"≥ {100 * value:g} %" in glance
    assert f"mean normal force ≥ {FORCE_TARGETS['least_mean_force_n']:g} N" in glance
    assert f"force error median ≤ {FORCE_TARGETS['force_err_median_n']:g} N or" in glance
    assert f"wiping speed ≥ {FORCE_TARGETS['least_wiping_speed_mps']:g} m/s" in glance
    assert f"at most {100 * MOSTLY_EXTRAPOLATED:g} % of the path outside" in glance


def test_the_headline_leaves_out_the_force_targets_of_a_run_that_asks_for_no_force() -> None:
    glance = _glance(_page())
    assert "contact ≥ 95 %" in glance and "mean normal force ≥" not in glance


def test_the_headline_gives_the_measured_ranges_over_the_paths() -> None:
    glance = _glance(_full_page())
    assert "contact 98.7-100 %" in glance and "mean normal force 8.7-12.2 N" in glance


def test_the_summary_has_a_row_per_path_within_the_range_with_the_row_minimum_in_bold() -> None:
    inside = _tables(_full_page(), "summary")[0]
    assert [row[0] for row in inside] == ["sink_a / front_edge_ltr", "sink_b / inner_rim"]
    # the columns: path, then ProSIP, ProMP, kernel regression, constant for each error
    first, second = inside
    assert first[1:5] == ["0.5", "0.6", "<b>0.3</b>", "0.9"]
    assert second[1:5] == ["<b>0.2</b>", "0.7", "0.4", "0.8"]
    assert all(cell == "<b>1</b>" for cell in (first[5], second[5]))  # ProSIP's rotation
    assert len(first) == 1 + 3 * 4  # the variant prosip-object-paper is not a column


def test_the_extrapolated_paths_are_in_a_second_table_saying_no_method_knows_the_truth() -> None:
    page = _full_page()
    outside = _tables(page, "summary")[1]
    assert [row[0] for row in outside] == ["rabbit / back"]
    assert outside[0][3] == "<b>2.5</b>" and outside[0][-1] == "100"
    summary = page[page.index('<section id="summary">') :]
    assert "no method can know the truth" in summary[: summary.index("</section>")]


def test_a_failed_path_is_named_with_its_error_and_the_other_paths_rows_are_present(
    tmp_path: Path,
) -> None:
    error = "prosip plan: error: pose 12 of the motion is out of reach"
    validation = FORCED.replace(",shortfall\n", ",shortfall,failure\n").replace(
        "< 0.1\n", "< 0.1,\n"
    )
    validation = validation.replace("9.0,0,\n", "9.0,0,,\n") + f"sink_b,crossing,,,,,,{error}\n"
    page = _full_page(validation)
    glance = _glance(page)
    assert "<b>1 of 3</b> simulated paths meet every target" in glance
    failed = f"failed: sink_b / crossing: {error}"
    assert failed in glance and glance.index(failed) < glance.index("Measured on the 2")
    main = _tables(page, "validation")[0]
    assert [row[0] for row in main] == [
        "sink_a / front_edge_ltr", "sink_a / inner_rim", "sink_b / crossing"
    ]  # fmt: skip
    assert main[2][-1] == f"failed: {error}"
    file = tmp_path / "index.html"
    file.write_text(page, encoding="utf-8")
    assert load_page(chromium_or_skip(), file).problems == []


def _layout(chromium: str, page: Path, width: int) -> dict[str, float]:
    """The page's scroll width and the right edge of its widest table outside a
    ``<details>`` [px], in a window ``width`` px wide."""
    expression = """JSON.stringify({
      scroll: document.documentElement.scrollWidth,
      tables: Math.max(0, ...[...document.querySelectorAll('table')]
        .filter(t => !t.closest('details')).map(t => t.getBoundingClientRect().right)),
    })"""
    with tempfile.TemporaryDirectory() as profile:
        devtools = _DevTools(chromium, Path(profile))
        try:
            session = _page_session(devtools, page.resolve().as_uri())
            metrics = {"width": width, "height": 900, "deviceScaleFactor": 1, "mobile": False}
            devtools.call("Emulation.setDeviceMetricsOverride", metrics, session)
            value = devtools.call(
                "Runtime.evaluate", {"expression": expression, "returnByValue": True}, session
            )["result"]["value"]
        finally:
            devtools.close()
    return dict(json.loads(value))


def test_the_page_at_1280_px_has_no_horizontal_scroll_and_every_main_table_fits(
    tmp_path: Path,
) -> None:
    chromium = chromium_or_skip()
    generalization = _generalization()
    generalization["path"] = "front_edge_ltr_with_a_long_name"
    generalization["object"] = generalization["object"] + "_twisted"
    extra = {f"some_long_metric_name_{k}_ratio": ["0.123456"] * 3 for k in range(25)}
    validation = pd.DataFrame(
        {
            "object": ["sink_a_twisted", "sink_b", "rabbit"], "path": "front_edge_ltr_long",
            "contact_fraction": "0.99", "mean_force_n": "11.5", "force_err_median_n": "0.2",
            "tracking_err_mm": "0.5", "band_cleaned_fraction": "1",
            "sponge_band_cleaned_fraction": "0.5", "wiping_speed_mps": "0.06",
            "out_of_range": ["0", "1", "0.6"], **extra,
            "shortfall": "sponge_band_cleaned_fraction 0.548 < 0.90 (by 0.352); " * 4,
        }
    )  # fmt: skip
    evaluation = pd.DataFrame(
        {"method": ["prosip", "promp_time", "kernel_regression", "constant"],
         "series": "front_edge_rtl_turned", "n_trials": "11", "n_points": "530",
         "log_lik": "27.2840", "rmse_xi": "0.068", "rmse_d": "0.00118255", "rmse_q": "0.096",
         "rmse_f_n": "3.65802"}
    )  # fmt: skip
    tables = [
        ReportTable("model_evaluation", *table_caption("model_evaluation"), evaluation),
        ReportTable("generalization", *table_caption("generalization"), generalization),
        ReportTable("validation", *table_caption("validation"), validation),
    ]
    recordings = [
        RecordingLink(
            "sink_a_twisted / front_edge_ltr",
            "rerun results/demo/recordings/sink_a_twisted/front_edge_ltr.rrd",
            7_400_000,
            ("sink_a_twisted", "front_edge_ltr"),
            PNG,
        )
    ] * 4
    page = tmp_path / "index.html"
    page.write_text(
        report_page("demo", None, tables, [], recordings, pictures=True), encoding="utf-8"
    )
    layout = _layout(chromium, page, 1280)
    assert layout["scroll"] <= 1280
    assert 0 < layout["tables"] <= 1280


def test_the_model_evaluation_shows_errors_in_mm_and_degrees_and_keeps_the_csv() -> None:
    evaluation = pd.DataFrame(
        {"method": ["prosip", "constant"], "series": "ltr", "n_trials": "12", "n_points": "528",
         "log_lik": ["12.3", "27.8"], "rmse_d": ["0.001", "0.002"],
         "rmse_q": ["0.01", "0.001"]}
    )  # fmt: skip
    table = ReportTable("model_evaluation", *table_caption("model_evaluation"), evaluation)
    page = report_page("demo", None, [table], [], [])
    main, full = _tables(page, "model-evaluation")
    position, rotation = 1e3 * np.sqrt(3) * 0.001, np.rad2deg(2 * np.arcsin(np.sqrt(3) * 0.01))
    assert main[0][-2:] == [f"<b>{position:.3g}</b>", f"{rotation:.3g}"]
    assert main[1][-3] == "<b>27.8</b>"  # the higher log-likelihood
    assert full[0] == ["prosip", "ltr", "12", "528", "12.3", "0.001", "0.01"]
    assert "leave-one-trial-out" in table.caption.lower() and "[mm]" in table.caption


def test_every_path_picture_is_embedded_beside_its_command_and_a_missing_one_says_so() -> None:
    other = base64.b64decode(PNG_2)
    recordings = [
        RecordingLink("the demonstrations", "rerun results/demo/recordings/dataset.rrd", 10),
        RecordingLink("sink_a / rim", "rerun a/rim.rrd", 10, ("sink_a", "rim"), other),
        RecordingLink("sink_b / rim", "rerun b/rim.rrd", 10, ("sink_b", "rim"), None),
    ]
    page = report_page("demo", None, [], [], recordings, pictures=True)
    cards = re.findall(r'<figure class="card">(.*?)</figure>', page)
    assert len(cards) == 3 and "no picture" not in cards[0]
    assert (
        f"data:image/png;base64,{PNG_2}" in cards[1] and "<code>rerun a/rim.rrd</code>" in cards[1]
    )
    assert "no picture" in cards[2] and "<code>rerun b/rim.rrd</code>" in cards[2]


PNG_2 = (
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNk+M9QDwADhgGAWjR9awAAAABJRU5E"
    "rkJggg=="
)


def test_with_models_from_elsewhere_the_page_says_whence_and_flags_an_extrapolated_path() -> None:
    validation = FORCED.replace("12.0,0.1,", "12.0,1,")
    table = ReportTable("validation", *table_caption("validation"), _cells(validation))
    page = report_page("lab", None, [table], [], [], models_from="results/demo/models")
    intro = page[page.index('<p class="caption">') : page.index('<div class="glance">')]
    assert "came from results/demo/models" in intro and "no demonstrations" in intro
    assert "the demonstrations, the learned model" not in page
    main = _tables(page, "validation")[0]
    assert main[1][0] == "sink_a / inner_rim" and "100 (extrapolated)" in main[1]
    assert '<td class="warn">100 (extrapolated)</td>' in page
    assert "sink_a / inner_rim (100 %)" in _glance(page)
