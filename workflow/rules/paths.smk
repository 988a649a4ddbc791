# Paper V-C, V-D and VI-B: new surface paths on (unseen) objects, the motions the models and the
# baselines generate on them and, in the demo world, their errors against the demonstrator's own
# motion; then every configured motion planned for the 9-DoF platform (IK, TOPP-RA), checked in
# a MuJoCo simulation of the robot cleaning the object, and recorded. Two jobs a path, so that a
# path the robot cannot follow keeps its motions (Snakemake deletes a failed job's outputs).


rule path_motions:
    input:
        unpack(path_motions_input),
    output:
        path_motions_output("{object}", "{path}"),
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
