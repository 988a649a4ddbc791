# Paper V-D and VI-B.3: every generated motion planned for the 9-DoF platform (IK, TOPP-RA) and
# checked in a MuJoCo simulation of the robot cleaning the object.


def plan_command(obj, path):
    """``prosip plan``: the configured motion as a trajectory of the platform."""
    return command_line(
        "plan", "--dataset", DATA.description, "--motion", RESULTS.motion(obj, path),
        "--models", *SOURCE.files(), "--settings", settings("robot"),
        "--out", RESULTS.trajectory(obj, path),
    )  # fmt: skip


def simulate_command(obj, path):
    """``prosip simulate``: the trajectory run in MuJoCo, its metrics and its run table."""
    return command_line(
        "simulate", "--dataset", DATA.description, "--object", obj,
        "--trajectory", RESULTS.trajectory(obj, path), "--settings", settings("simulation"),
        "--out", RESULTS.validation(obj, path), "--run-out", RESULTS.simulation_run(obj, path),
    )  # fmt: skip


if not BATCH_JOBS:

    rule plan:
        input:
            motion=RESULTS.motion("{object}", "{path}"),
            models=SOURCE.files(),
            description=DATA.description,
        output:
            RESULTS.trajectory("{object}", "{path}"),
        params:
            command=lambda w: plan_command(w.object, w.path),
        log:
            logfile("plan", "{object}/{path}"),
        benchmark:
            benchfile("plan", "{object}/{path}")
        shell:
            "prosip {params.command} > {log} 2>&1"

    rule simulate:
        input:
            trajectory=RESULTS.trajectory("{object}", "{path}"),
            description=DATA.description,
            mesh=target_mesh,
        output:
            metrics=RESULTS.validation("{object}", "{path}"),
            run=RESULTS.simulation_run("{object}", "{path}"),
        params:
            command=lambda w: simulate_command(w.object, w.path),
        log:
            logfile("simulate", "{object}/{path}"),
        benchmark:
            benchfile("simulate", "{object}/{path}")
        shell:
            "prosip {params.command} > {log} 2>&1"
