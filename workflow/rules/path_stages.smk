# With job_grouping: batched (the default), two jobs a path run its stages, each in one
# `prosip batch`: its motions (annotated, conditioned and, in the demo world, compared and
# scored), then the robot's (planned, simulated and recorded). Each stage is a few seconds, of
# which starting Python, importing its libraries and loading the object's mesh took half. A path
# the robot cannot follow still keeps its motions. The stages' own rules are in paths.smk,
# robot.smk and record.smk; the commands are theirs.


def path_motions_input(wildcards):
    """What a path's motion stages read that none of them makes."""
    files = annotate_input(wildcards) | {"models": SOURCE.files()}
    return (files | comparison_input()) if GENERATED else files


def path_motions_commands(wildcards):
    """The motion stages of a path, in the order they depend on each other."""
    key = (wildcards.object, wildcards.path)
    compared = [*comparison_commands(*key), evaluate_command(*key)] if GENERATED else []
    return batch_options([annotate_command(*key), condition_command(*key), *compared])


def path_robot_commands(wildcards):
    """The robot stages of a path, in the order they depend on each other."""
    key = (wildcards.object, wildcards.path)
    return batch_options([plan_command(*key), simulate_command(*key), record_path_command(*key)])


if BATCH_JOBS:

    rule path_motions:
        input:
            unpack(path_motions_input),
        output:
            RESULTS.path_table("{object}", "{path}"),
            RESULTS.motion("{object}", "{path}"),
            [RESULTS.motion("{object}", "{path}", m) for m in COMPARED] if GENERATED else [],
            evaluation_output("{object}", "{path}") if GENERATED else [],
        params:
            commands=path_motions_commands,
        log:
            logfile("path_motions", "{object}/{path}"),
        benchmark:
            benchfile("path_motions", "{object}/{path}")
        shell:
            "prosip batch {params.commands} > {log} 2>&1"

    rule path_robot:
        input:
            motion=RESULTS.motion("{object}", "{path}"),
            models=SOURCE.files(),
            description=DATA.description,
            mesh=target_mesh,
        output:
            RESULTS.trajectory("{object}", "{path}"),
            RESULTS.validation("{object}", "{path}"),
            RESULTS.simulation_run("{object}", "{path}"),
            RESULTS.recording("{object}", "{path}"),
        params:
            commands=path_robot_commands,
        log:
            logfile("path_robot", "{object}/{path}"),
        benchmark:
            benchfile("path_robot", "{object}/{path}")
        shell:
            "prosip batch {params.commands} > {log} 2>&1"
