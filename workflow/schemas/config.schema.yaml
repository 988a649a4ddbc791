$schema: "https://json-schema.org/draft/2020-12/schema"
title: prosip workflow configuration
description: >
  Settings of every stage; the defaults here are the library's defaults (a test checks that
  they agree with the settings dataclasses).
type: object
additionalProperties: false
properties:
  dataset:
    description: dataset folder holding dataset.yaml, objects/, demos/ (results go to results/<its name>)
    type: string
    default: data/demo
  demo:
    description: the folder of the demo world; when `dataset` is this folder, the first rule generates it with `prosip synth`
    type: string
    default: data/demo
  models:
    description: where the models come from; null trains them on the dataset's own demonstrations, a dataset folder trains them on that dataset's, any other folder is read as a folder of sub-model files
    type: [string, "null"]
    default: null
  synth:
    description: the demo world (prosip synth)
    type: object
    default: {}
    additionalProperties: false
    properties:
      seed: {type: integer, default: 7}
      trials:
        type: array
        items: {type: integer, minimum: 1}
        minItems: 4
        maxItems: 4
        default: [12, 11, 11, 11]
        description: trials of each of the four demo series
      rate_hz: {type: number, exclusiveMinimum: 0, default: 240.0, description: "capture rate [Hz]"}
      length_units: {enum: [Meters, Centimeters, Millimeters], default: Millimeters, description: "Length Units of the Motive exports"}
  filter:
    type: object
    default: {}
    additionalProperties: false
    properties:
      max_gap_s: {type: number, minimum: 0, default: 0.1, description: "longest gap interpolated [s]; longer ones split the trial"}
      cutoff_hz: {type: number, exclusiveMinimum: 0, default: 12.0, description: "Butterworth cut-off [Hz]"}
      order: {type: integer, minimum: 1, default: 3}
      target_rate_hz: {type: number, exclusiveMinimum: 0, default: 200.0, description: "rate after downsampling [Hz]"}
      min_part_s: {type: number, minimum: 0, default: 0.5, description: "shorter parts are dropped [s]"}
  segmentation:
    type: object
    default: {}
    additionalProperties: false
    properties:
      enter: {type: number, default: -0.0001, description: "contact begins below this face-to-surface distance [m]"}
      leave: {type: number, default: 0.0001, description: "contact ends above this distance [m]"}
      min_phase_s: {type: number, minimum: 0, default: 0.2}
      radius: {type: number, exclusiveMinimum: 0, default: 0.02, description: "face neighbourhood radius [m]"}
      spacing: {type: number, exclusiveMinimum: 0, default: 0.002, description: "neighbourhood sample spacing [m]"}
  projection:
    type: object
    default: {}
    additionalProperties: false
    properties:
      radius: {type: number, exclusiveMinimum: 0, default: 0.02}
      spacing: {type: number, exclusiveMinimum: 0, default: 0.0015}
      band: {type: number, exclusiveMinimum: 0, default: 0.001, description: "gap band forming the contact point [m]"}
      smoothing_length: {type: number, exclusiveMinimum: 0, default: 0.005, description: "cut-off wavelength of the contact path smoothing along its arc length [m]"}
      tangent_window: {type: number, exclusiveMinimum: 0, default: 0.006, description: "arc length of the tangent chord [m]"}
  surface:
    type: object
    default: {}
    additionalProperties: false
    properties:
      radius: {type: integer, minimum: 1, default: 5, description: "libigl curvature fitting radius [rings]"}
      bounds_quantile: {type: number, minimum: 0, exclusiveMaximum: 0.5, default: 0.0, description: "normalise curvature by these quantiles of the object instead of its min and max (0, the paper's choice)"}
  paths:
    type: object
    default: {}
    additionalProperties: false
    properties:
      spacing: {type: number, exclusiveMinimum: 0, default: 0.001, description: "point spacing along a new path [m]"}
      snap_tolerance: {type: number, exclusiveMinimum: 0, default: 0.005, description: "a path file's picked point must lie this close to a vertex of its object, to which it is snapped [m]"}
  model:
    type: object
    default: {}
    additionalProperties: false
    properties:
      features: {enum: [mean, k1k2, phase], default: mean, description: "basis input: mean curvature (paper), [kappa1, kappa2], or normalised time (the ProMP baseline)"}
      curvature: {enum: [object, tool], default: tool, description: "scale of the curvatures: normalised by each object's min and max (the paper's), or times the sponge's half-width (the same for the same physical edge on any object)"}
      n_basis: {type: integer, minimum: 1, default: 8, description: "RBFs per output dimension"}
      width_scale: {type: number, exclusiveMinimum: 0, default: 0.5, description: "RBF width in standard deviations of the feature"}
      k0: {type: number, exclusiveMinimum: 0, default: 1.0, description: "strength of the normal-inverse-Wishart prior"}
      mle_max_iter: {type: integer, minimum: 1, default: 300}
      map_max_iter: {type: integer, minimum: 0, default: 100}
      tol: {type: number, minimum: 0, default: 1.0e-06, description: "stop when the objective gains less than this per point [nats]"}
      eps_p:
        type: array
        items: {type: number}
        minItems: 7
        maxItems: 7
        default: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        description: "path uncertainty vector of eq. 10 [m, m, m, -, -, -, rad]"
      jitter: {type: number, minimum: 0, default: 1.0e-10}
  conditioning:
    description: generating a motion on a path (paper V-C)
    type: object
    default: {}
    additionalProperties: false
    properties:
      aggregation: {enum: [paper, intent], default: intent, description: "paper: all N + 1 sub-models weighted by likelihood (eq. 12); intent: the sub-model of the path's declared series against the combined one"}
  evaluation:
    type: object
    default: {}
    additionalProperties: false
    properties:
      point_stride: {type: integer, minimum: 1, default: 10, description: "score every k-th point of a held-out trial"}
      kernel:
        type: object
        default: {}
        additionalProperties: false
        properties:
          bandwidth: {type: number, exclusiveMinimum: 0, default: 0.3}
          noise: {type: number, minimum: 0, default: 1.0e-08}
          max_kernel_elements: {type: integer, minimum: 1, default: 8388608}
  robot:
    description: planning the generated motions for the 9-DoF platform (the platform itself is in dataset.yaml)
    type: object
    default: {}
    additionalProperties: false
    properties:
      tcp_speed: {type: [number, "null"], exclusiveMinimum: 0, default: null, description: "TCP speed limit [m/s]; null: the median speed of the demonstrations"}
      clearance: {type: number, minimum: 0, default: 0.02, description: "approach and retreat along the tool axis [m]"}
      spacing: {type: number, exclusiveMinimum: 0, default: 0.001, description: "spacing of the approach and retreat poses [m]"}
      rate_hz: {type: number, exclusiveMinimum: 0, default: 500.0, description: "control rate of the trajectories [Hz]"}
      margin: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0.0, description: "fraction taken off every limit before timing"}
      max_joint_jump: {type: number, exclusiveMinimum: 0, default: 0.25, description: "largest joint change between neighbouring poses before it counts as an IK branch jump [rad, m]"}
  simulation:
    description: the MuJoCo validation of every trajectory (paper V-D, VI-B.3)
    type: object
    default: {}
    additionalProperties: false
    properties:
      band_distance: {type: number, exclusiveMinimum: 0, default: 0.005, description: "faces within this of the path form the target band [m]"}
      prism_margin: {type: number, exclusiveMinimum: 0, default: 0.03, description: "faces within the sponge's half-diagonal plus this of the path are collidable prisms [m]"}
      contact_radius: {type: number, exclusiveMinimum: 0, default: 0.005, description: "a path point is in contact when the pad's centre passed within this of it in contact [m]"}
      clean_tolerance: {type: number, minimum: 0, default: 0.002, description: "a cleaned face's vertices lie within this of the pad's face plane [m]"}
      scene:
        type: object
        default: {}
        additionalProperties: false
        properties:
          timestep: {type: number, exclusiveMinimum: 0, default: 0.002, description: "[s]"}
          sponge_stiffness: {type: number, exclusiveMinimum: 0, default: 1500.0, description: "spring of the sponge's slide [N/m]"}
          sponge_damping: {type: number, minimum: 0, default: 20.0, description: "[N s/m]"}
          friction: {type: number, minimum: 0, default: 0.5, description: "Coulomb friction of the sponge on the object"}
          prism_depth: {type: number, exclusiveMinimum: 0, default: 0.004, description: "how far each face near the path is extruded inwards into a prism [m]"}
          max_prisms: {type: integer, minimum: 1, default: 50000, description: "refuse scenes with more prisms (compiling takes about 0.2 ms a prism)"}
          pad_spheres:
            type: array
            items: {type: integer, minimum: 1}
            minItems: 2
            maxItems: 2
            default: [6, 4]
            description: "the sponge's cleaning face collides as this bed of spheres (along tool x, y)"
          contact_solref:
            type: array
            items: {type: number, exclusiveMinimum: 0}
            minItems: 2
            maxItems: 2
            default: [0.01, 2.0]
            description: "MuJoCo's contact (time constant [s], damping ratio)"
          axis_stiffness: {type: number, exclusiveMinimum: 0, default: 100000.0, description: "position gain of the linear axes' servos [N/m]"}
          axis_damping: {type: number, exclusiveMinimum: 0, default: 5000.0, description: "velocity gain of the linear axes' servos [N s/m]"}
      gains:
        type: object
        default: {}
        additionalProperties: false
        properties:
          translation_stiffness:
            type: array
            items: {type: number, exclusiveMinimum: 0}
            minItems: 3
            maxItems: 3
            default: [2000.0, 2000.0, 300.0]
            description: "impedance along the tool x, y, z [N/m]: soft along the tool normal"
          rotation_stiffness:
            type: array
            items: {type: number, exclusiveMinimum: 0}
            minItems: 3
            maxItems: 3
            default: [60.0, 60.0, 60.0]
            description: "impedance about the tool x, y, z [N m/rad]"
          damping_ratio: {type: number, minimum: 0, default: 1.0, description: "zeta of the task-space damping"}
          posture_stiffness: {type: number, minimum: 0, default: 10.0, description: "null-space pull towards the commanded joints [N m/rad]"}
          posture_damping: {type: number, minimum: 0, default: 0.5, description: "null-space damping [N m s/rad]"}
          acceleration_feedforward: {type: boolean, default: true, description: "add M qdd of the commanded motion to the torques"}
      progress_every: {type: integer, minimum: 1, default: 250, description: "simulation steps between progress updates"}
