# Rerun recordings of what the workflow did, and the report page a user reads first (README,
# "Looking at results"): the demonstrations on the training object, each path's motion, plan and
# simulation, and results/<ds>/report/index.html.

if RECORDED:

    rule record_dataset:
        input:
            features=RESULTS.features(),
            curvature=RESULTS.curvature(RECORDED_OBJECT),
            mesh=LAYOUT.object_files[RECORDED_OBJECT],
            description=DATA.description,
            trials=list(dict.fromkeys(RESULTS.series("demos", s) for s, _ in RECORDED_TRIALS)),
        output:
            RESULTS.dataset_recording,
        params:
            object=RECORDED_OBJECT,
            trials=[RESULTS.series("demos", s) / t for s, t in RECORDED_TRIALS],
        log:
            logfile("record_dataset", "dataset"),
        benchmark:
            benchfile("record_dataset", "dataset")
        shell:
            "prosip record-dataset --dataset {input.description} --object {params.object} --curvature {input.curvature} --features {input.features} --trials {params.trials} --out {output} > {log} 2>&1"


rule report_page:
    input:
        **report_page_input(),
    output:
        report(RESULTS.report("index.html"), caption="../report/index.rst", category="Report page"),
    params:
        name=DATA.name,
        paths=path_recordings(),
        pictures=path_pictures(),
        models_from=models_from(),
    log:
        logfile("report_page", "report_page"),
    benchmark:
        benchfile("report_page", "report_page")
    shell:
        "prosip report-page --name {params.name} --features {input.features} --tables {input.tables} --figures {input.figures} --recordings {input.recordings} {params.paths} --pictures {params.pictures} --models-from={params.models_from:q} --out {output} > {log} 2>&1"
