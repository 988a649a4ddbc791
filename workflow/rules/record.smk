# Rerun recordings of what the workflow did, and the report page a user reads first (README,
# "Looking at results"): the demonstrations on the training object, each path's motion, plan and
# simulation, and results/<ds>/report/index.html.

RECORDED = SOURCE.layout is LAYOUT and bool(TRIALS)
"""This run's own demonstrations (it trained its models on them) get a dataset recording."""


def recorded_trials():
    """The trials of the dataset recording: those on the object the first series is on."""
    recorded = LAYOUT.series_objects[TRIALS[0][0]]
    return recorded, [(s, t) for s, t in TRIALS if LAYOUT.series_objects[s] == recorded]


if RECORDED:
    RECORDED_OBJECT, RECORDED_TRIALS = recorded_trials()

    rule record_dataset:
        input:
            features=RESULTS.features(),
            curvature=RESULTS.curvature(RECORDED_OBJECT),
            mesh=LAYOUT.object_files[RECORDED_OBJECT],
            description=DATA.description,
            raw=[RESULTS.trial("demos", s, t, "raw") for s, t in RECORDED_TRIALS],
            segmented=[RESULTS.trial("demos", s, t, "segmented") for s, t in RECORDED_TRIALS],
        output:
            RESULTS.dataset_recording,
        params:
            object=RECORDED_OBJECT,
            trials=[RESULTS.trial("demos", s, t, "raw").parent for s, t in RECORDED_TRIALS],
        log:
            logfile("record_dataset", "dataset"),
        benchmark:
            benchfile("record_dataset", "dataset")
        shell:
            "prosip record-dataset --dataset {input.description} --object {params.object} --curvature {input.curvature} --features {input.features} --trials {params.trials} --out {output} > {log} 2>&1"


def record_path_command(obj, path):
    """``prosip record-path``: the path's motion, plan and simulation as a Rerun recording."""
    return command_line(
        "record-path", "--dataset", DATA.description, "--object", obj,
        "--motion", RESULTS.motion(obj, path), "--trajectory", RESULTS.trajectory(obj, path),
        "--simulation", RESULTS.simulation_run(obj, path), "--out", RESULTS.recording(obj, path),
    )  # fmt: skip


if not BATCH_JOBS:

    rule record_path:
        input:
            motion=RESULTS.motion("{object}", "{path}"),
            trajectory=RESULTS.trajectory("{object}", "{path}"),
            simulation=RESULTS.simulation_run("{object}", "{path}"),
            description=DATA.description,
            mesh=target_mesh,
        output:
            RESULTS.recording("{object}", "{path}"),
        params:
            command=lambda w: record_path_command(w.object, w.path),
        log:
            logfile("record_path", "{object}/{path}"),
        benchmark:
            benchfile("record_path", "{object}/{path}")
        shell:
            "prosip {params.command} > {log} 2>&1"


rule report_page:
    input:
        features=[RESULTS.features()] if RECORDED else [],
        tables=[
            *([RESULTS.report("model_evaluation.csv")] if RECORDED else []),
            *([RESULTS.report("generalization.csv")] if GENERATED else []),
            *([RESULTS.report("validation.csv")] if PATHS else []),
        ],
        figures=[
            *([RESULTS.report("dataset.png")] if RECORDED else []),
            *([RESULTS.report(f"motion_{f}.png") for f in ("xi", "weights")] if GENERATED else []),
        ],
        recordings=[
            *([RESULTS.dataset_recording] if RECORDED else []),
            *(RESULTS.recording(o, p) for o, p in PATHS),
        ],
    output:
        report(RESULTS.report("index.html"), caption="../report/index.rst", category="Report page"),
    params:
        name=DATA.name,
    log:
        logfile("report_page", "report_page"),
    benchmark:
        benchfile("report_page", "report_page")
    shell:
        "prosip report-page --name {params.name} --features {input.features} --tables {input.tables} --figures {input.figures} --recordings {input.recordings} --out {output} > {log} 2>&1"
