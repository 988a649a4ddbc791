# Paper Section IV: raw tracking exports -> filtered, transformed, segmented, projected
# demonstrations -> one features table. The same stages run on the demo world's noise-free
# poses ("reference" stream), in the same job, to check the dataset against the truth.


# These rules build the dataset of either dataset of the run (the one the models come from,
# too): {ds} is its results folder's name.


STAGES = ("filtered", "tool", "segmented", "projected", "features")
"""The tables of a trial after each stage, made by one `prosip demonstration` job (the tracking
export's trials start with its raw table, `raw`)."""


def description(wildcards):
    return layout(wildcards).data.description


def with_reference(lay):
    """Whether a dataset's trials also go through the stages on their noise-free poses: the
    demo world's, when it is the run's own dataset."""
    return GENERATED and lay is LAYOUT


def demonstration_command(lay, series, trial, reference):
    """``prosip demonstration`` of one trial: every stage of its tracking export (and with
    ``reference`` of its noise-free poses), as one quoted command line."""
    folder = lambda stream: lay.results.trial(stream, series, trial, "raw").parent
    arguments = [
        lay.data.tracking_export(series, trial),
        "--dataset", lay.data.description, "--series", series, "--trial", trial,
        "--surface", lay.results.curvature(lay.series_objects[series]),
        "--out-dir", folder("demos"),
    ]  # fmt: skip
    if reference:
        arguments += ["--reference", lay.data.truth(series, trial)]
        arguments += ["--reference-dir", folder("reference")]
    arguments += ["--settings", settings("filter", "segmentation", "projection")]
    return command_line("demonstration", *arguments)


def demonstration_input(lay, series, trials, reference):
    """The exports (and with ``reference`` the truths) of a series' trials, its object's mesh
    and curvature, and the description."""
    files = {
        "exports": [lay.data.tracking_export(series, t) for t in trials],
        "mesh": lay.object_files[lay.series_objects[series]],
        "surface": lay.results.curvature(lay.series_objects[series]),
        "description": lay.data.description,
    }
    if reference:
        files["truths"] = [lay.data.truth(series, t) for t in trials]
    return files


def demonstration_output(results, series, trials, reference):
    """Every stage table of a series' trials in a results folder, with their reference's."""
    streams = [("demos", ("raw", *STAGES))] + ([("reference", STAGES)] if reference else [])
    return [
        results.trial(stream, series, t, stage)
        for t in trials
        for stream, stages in streams
        for stage in stages
    ]


if not BATCH_JOBS:

    rule demonstration:
        input:
            unpack(lambda w: demonstration_input(layout(w), w.series, [w.trial], False)),
        output:
            demonstration_output(ANY, "{series}", ["{trial}"], reference=False),
        params:
            command=lambda w: demonstration_command(layout(w), w.series, w.trial, False),
        log:
            ANY.log("demonstration", "{series}/{trial}"),
        benchmark:
            ANY.benchmark("demonstration", "{series}/{trial}")
        shell:
            "prosip {params.command} > {log} 2>&1"

    if GENERATED:

        # the demo world's trials, with their noise-free poses in the same job
        rule demonstration_and_reference:
            input:
                unpack(lambda w: demonstration_input(LAYOUT, w.series, [w.trial], True)),
            output:
                demonstration_output(RESULTS, "{series}", ["{trial}"], reference=True),
            params:
                command=lambda w: demonstration_command(LAYOUT, w.series, w.trial, True),
            log:
                logfile("demonstration_and_reference", "{series}/{trial}"),
            benchmark:
                benchfile("demonstration_and_reference", "{series}/{trial}")
            shell:
                "prosip {params.command} > {log} 2>&1"

        ruleorder: demonstration_and_reference > demonstration

else:
    # One rule a series, named for its dataset and series: its trials are its outputs, which
    # one pattern cannot give. The trials' commands run in one `prosip batch`.
    for lay in LAYOUTS.values():
        for series in dict.fromkeys(s for s, _ in lay.trials):
            trials = [t for s, t in lay.trials if s == series]
            reference = with_reference(lay)

            rule:
                name:
                    re.sub(r"\W", "_", f"demonstrations_{lay.data.name}_{series}")
                input:
                    **demonstration_input(lay, series, trials, reference),
                output:
                    demonstration_output(lay.results, series, trials, reference),
                params:
                    commands=batch_options(
                        demonstration_command(lay, series, t, reference) for t in trials
                    ),
                log:
                    lay.results.log("demonstrations", series),
                benchmark:
                    lay.results.benchmark("demonstrations", series)
                shell:
                    "prosip batch {params.commands} > {log} 2>&1"


rule surface:
    input:
        mesh=object_mesh,
        description=description,
    output:
        ANY.curvature("{object}"),
    params:
        settings=settings("surface"),
    log:
        ANY.log("surface", "{object}"),
    benchmark:
        ANY.benchmark("surface", "{object}")
    shell:
        "prosip surface --dataset {input.description} --object {wildcards.object} --out {output} --settings '{params.settings}' > {log} 2>&1"


def trial_features(stream):
    """Every trial's features of a stream, for a {ds} rule."""
    return lambda w: [layout(w).results.trial(stream, s, t, "features") for s, t in layout(w).trials]


rule dataset:
    input:
        trial_features("demos"),
    output:
        table=ANY.features(),
        by_trial=directory(ANY.by_trial()),
    log:
        ANY.log("dataset", "dataset"),
    benchmark:
        ANY.benchmark("dataset", "dataset")
    shell:
        "prosip dataset {input} --out {output.table} --by-trial {output.by_trial} > {log} 2>&1"


rule reference_dataset:
    input:
        trial_features("reference"),
    output:
        table=ANY.features("reference"),
        by_trial=directory(ANY.by_trial("reference")),
    log:
        ANY.log("reference_dataset", "reference_dataset"),
    benchmark:
        ANY.benchmark("reference_dataset", "reference_dataset")
    shell:
        "prosip dataset {input} --out {output.table} --by-trial {output.by_trial} > {log} 2>&1"


rule check_reference:
    input:
        features=RESULTS.features(),
        reference=RESULTS.features("reference"),
        description=DATA.description,
        truth=[DATA.truth(s, t) for s, t in TRIALS],
    output:
        RESULTS.reference_check,
    params:
        settings=settings("filter"),
    log:
        logfile("check_reference", "check_reference"),
    benchmark:
        benchfile("check_reference", "check_reference")
    shell:
        "prosip check-reference --features {input.features} --reference {input.reference} --dataset {input.description} --settings '{params.settings}' --out {output} > {log} 2>&1"
