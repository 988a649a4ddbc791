# The demo world (README): a simulated lab, generated when the run uses it (as its dataset,
# or as the dataset its models are trained on).

if DEMO_LAYOUT is not None:

    rule synth:
        output:
            DEMO_LAYOUT.data.description,
            [DEMO_LAYOUT.data.mesh(o) for o in DEMO_LAYOUT.objects],
            [DEMO_LAYOUT.data.tracking_export(s, t) for s, t in DEMO_LAYOUT.trials],
            [DEMO_LAYOUT.data.force_export(s, t) for s, t in DEMO_LAYOUT.trials],
            [DEMO_LAYOUT.data.truth(s, t) for s, t in DEMO_LAYOUT.trials],
        params:
            folder=lambda w, output: Path(output[0]).parent,
            settings=settings("synth"),
        log:
            DEMO_LAYOUT.results.log("synth", "synth"),
        benchmark:
            DEMO_LAYOUT.results.benchmark("synth", "synth")
        shell:
            "prosip synth {params.folder} --settings '{params.settings}' > {log} 2>&1"

    rule demo_paths:
        input:
            DEMO_LAYOUT.data.description,
            [DEMO_LAYOUT.data.mesh(o) for o in DEMO_LAYOUT.objects],
        output:
            [DEMO_LAYOUT.data.path_file(o, p) for o, p in DEMO_LAYOUT.paths],
        params:
            folder=lambda w, input: Path(input[0]).parent,
        log:
            DEMO_LAYOUT.results.log("demo_paths", "demo_paths"),
        benchmark:
            DEMO_LAYOUT.results.benchmark("demo_paths", "demo_paths")
        shell:
            "prosip synth-paths {params.folder} > {log} 2>&1"
