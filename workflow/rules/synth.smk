# The demo world (README): a simulated lab, generated when it is the dataset of the run.

if GENERATED:

    rule synth:
        output:
            DATA.description,
            [DATA.mesh(o) for o in OBJECTS],
            [DATA.tracking_export(s, t) for s, t in TRIALS],
            [DATA.truth(s, t) for s, t in TRIALS],
        params:
            settings=settings("synth"),
        log:
            logfile("synth", "synth"),
        benchmark:
            benchfile("synth", "synth")
        shell:
            "prosip synth {DATASET} --settings '{params.settings}' > {log} 2>&1"

    rule demo_paths:
        input:
            DATA.description,
            [DATA.mesh(o) for o in OBJECTS],
        output:
            [DATA.path_file(o, p) for o, p in PATHS],
        log:
            logfile("demo_paths", "demo_paths"),
        benchmark:
            benchfile("demo_paths", "demo_paths")
        shell:
            "prosip synth-paths {DATASET} > {log} 2>&1"
