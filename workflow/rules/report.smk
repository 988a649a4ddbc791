# The report: one table per result kind over all paths, and the figures.


rule figure_dataset:
    input:
        RESULTS.features(),
    output:
        report(RESULTS.report("dataset.png"), caption="../report/dataset.rst", category="Dataset"),
    log:
        logfile("figure_dataset", "figure_dataset"),
    benchmark:
        benchfile("figure_dataset", "figure_dataset")
    shell:
        "prosip figure-dataset {input} --out {output} > {log} 2>&1"


rule generalization:
    input:
        [RESULTS.evaluation(o, p) for o, p in PATHS],
    output:
        table=report(
            RESULTS.report("generalization.csv"),
            caption="../report/generalization.rst",
            category="Generalization",
        ),
        markdown=RESULTS.report("generalization.md"),
        metadata=sidecar_path(RESULTS.report("generalization.csv")),
    log:
        logfile("generalization", "generalization"),
    benchmark:
        benchfile("generalization", "generalization")
    shell:
        "prosip report-generalization {input} --out {output.table} --markdown {output.markdown} > {log} 2>&1"


rule validation:
    input:
        runs=[RESULTS.validation(o, p) for o, p in PATHS],
        # the demo world's truth: the person's own force on each path
        truth=[RESULTS.evaluation(o, p) for o, p in PATHS] if GENERATED else [],
    output:
        table=report(
            RESULTS.report("validation.csv"),
            caption="../report/validation.rst",
            category="Validation",
        ),
        markdown=RESULTS.report("validation.md"),
        metadata=sidecar_path(RESULTS.report("validation.csv")),
    log:
        logfile("validation", "validation"),
    benchmark:
        benchfile("validation", "validation")
    shell:
        "prosip report-validation {input.runs} --truth {input.truth} --out {output.table} --markdown {output.markdown} > {log} 2>&1"


if GENERATED:

    rule figure_motions:
        # Paper Fig. 7 and 8: the training edge on the original and on the twisted sink.
        input:
            RESULTS.motion("sink_a", "front_edge_ltr"),
            RESULTS.motion("sink_a_twisted", "front_edge_ltr"),
        output:
            xi=report(
                RESULTS.report("motion_xi.png"),
                caption="../report/motion_xi.rst",
                category="Generalization",
            ),
            weights=report(
                RESULTS.report("motion_weights.png"),
                caption="../report/motion_weights.rst",
                category="Generalization",
            ),
        log:
            logfile("figure_motions", "figure_motions"),
        benchmark:
            benchfile("figure_motions", "figure_motions")
        shell:
            "prosip figure-motions --motions {input} --labels sink_a sink_a_twisted --xi-out {output.xi} --weights-out {output.weights} > {log} 2>&1"
