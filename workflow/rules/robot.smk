# Paper V-D and VI-B.3: every generated motion planned for the 9-DoF platform (IK, TOPP-RA) and
# checked in a MuJoCo simulation of the robot cleaning the object.


rule plan:
    input:
        motion=RESULTS.motion("{object}", "{path}"),
        models=SOURCE.files(),
        description=DATA.description,
    output:
        RESULTS.trajectory("{object}", "{path}"),
    params:
        settings=settings("robot"),
    log:
        logfile("plan", "{object}/{path}"),
    benchmark:
        benchfile("plan", "{object}/{path}")
    shell:
        "prosip plan --dataset {input.description} --motion {input.motion} --models {input.models} --settings '{params.settings}' --out {output} > {log} 2>&1"


rule simulate:
    input:
        trajectory=RESULTS.trajectory("{object}", "{path}"),
        description=DATA.description,
        mesh=target_mesh,
    output:
        metrics=RESULTS.validation("{object}", "{path}"),
        run=RESULTS.simulation_run("{object}", "{path}"),
    params:
        settings=settings("simulation"),
    log:
        logfile("simulate", "{object}/{path}"),
    benchmark:
        benchfile("simulate", "{object}/{path}")
    shell:
        "prosip simulate --dataset {input.description} --object {wildcards.object} --trajectory {input.trajectory} --settings '{params.settings}' --out {output.metrics} --run-out {output.run} > {log} 2>&1"
