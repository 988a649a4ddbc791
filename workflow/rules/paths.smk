# Paper V-C, V-D and VI-B: new surface paths on (unseen) objects, the motions the models and the
# baselines generate on them and, in the demo world, their errors against the demonstrator's own
# motion; then every configured motion planned for the 9-DoF platform (IK, TOPP-RA), checked in
# a MuJoCo simulation of the robot cleaning the object, and recorded. Two jobs a path, so that a
# path the robot cannot follow keeps its motions; its robot job records the failure.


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
    # The path's validation record, or the record of the stage that refused it (a path out of
    # reach): the other paths go on, and the report names this one. The trajectory, the run
    # table and the recording are the job's own files beside it (none when it failed).
    input:
        motion=RESULTS.motion("{object}", "{path}"),
        models=SOURCE.files(),
        description=DATA.description,
        mesh=target_mesh,
    output:
        RESULTS.validation("{object}", "{path}"),
    params:
        commands=path_robot_commands,
    log:
        logfile("path_robot", "{object}/{path}"),
    benchmark:
        benchfile("path_robot", "{object}/{path}")
    shell:
        "prosip batch {params.commands} > {log} 2>&1"
