# Generated from the settings dataclasses (prosip/cli/config.py: WorkflowConfig) by
#   prosip config-schema --out workflow/schemas/config.schema.yaml
# Do not edit: change a setting's default, range or description in its dataclass.
$schema: https://json-schema.org/draft/2020-12/schema
title: prosip workflow configuration (config.yaml)
type: object
additionalProperties: false
properties:
  dataset:
    description: dataset folder holding dataset.yaml, objects/, demos/ (results go to results/<its
      name>)
    default: data/demo
    type: string
  demo:
    description: the folder of the demo world; when `dataset` is this folder, the first rule
      generates it with `prosip synth`
    default: data/demo
    type: string
  models:
    description: where the models come from; null trains them on the dataset's own demonstrations,
      a dataset folder trains them on that dataset's, any other folder is read as a folder
      of sub-model files
    default: null
    type: [string, 'null']
  synth:
    description: the demo world (prosip synth)
    default: {}
    type: object
    additionalProperties: false
    properties:
      seed:
        description: seed of every random draw of the demo world
        default: 7
        type: integer
      trials:
        description: trials of each of the four demo series
        default: [12, 11, 11, 11]
        type: array
        items:
          type: integer
          minimum: 1
      rate_hz:
        description: capture rate [Hz]
        default: 240.0
        type: number
        minimum: 10.0
        maximum: 2000.0
      length_units:
        description: Length Units of the Motive exports
        default: Millimeters
        enum: [Meters, Centimeters, Millimeters]
  filter:
    description: gap filling, filtering and downsampling of the tracked recordings (paper
      IV-A.1)
    default: {}
    type: object
    additionalProperties: false
    properties:
      max_gap_s:
        description: longest gap interpolated [s]; longer ones split the trial
        default: 0.1
        type: number
        minimum: 0
      cutoff_hz:
        description: Butterworth cut-off [Hz]; below half the target rate
        default: 12.0
        type: number
        exclusiveMinimum: 0
      order:
        description: 'Butterworth order (the paper''s: 3)'
        default: 3
        type: integer
        minimum: 1
        maximum: 10
      target_rate_hz:
        description: rate after downsampling [Hz]
        default: 200.0
        type: number
        exclusiveMinimum: 0
        maximum: 10000.0
      min_part_s:
        description: shorter parts are dropped [s]
        default: 0.5
        type: number
        minimum: 0
  segmentation:
    description: free motion and interaction of every demonstration (paper IV-A.3)
    default: {}
    type: object
    additionalProperties: false
    properties:
      enter:
        description: 'contact begins below this face-to-surface distance [m] (negative: the
          sponge is pressed)'
        default: -0.0001
        type: number
      leave:
        description: contact ends above this distance [m]; above enter
        default: 0.0001
        type: number
      min_phase_s:
        description: shortest interaction phase kept [s]
        default: 0.2
        type: number
        minimum: 0
      radius:
        description: face neighbourhood radius [m]
        default: 0.02
        type: number
        exclusiveMinimum: 0
      spacing:
        description: neighbourhood sample spacing [m]
        default: 0.002
        type: number
        exclusiveMinimum: 0
  projection:
    description: projection of the interaction onto the surface (paper IV-A.4)
    default: {}
    type: object
    additionalProperties: false
    properties:
      radius:
        description: face neighbourhood radius [m]
        default: 0.02
        type: number
        exclusiveMinimum: 0
      spacing:
        description: neighbourhood sample spacing [m]
        default: 0.0015
        type: number
        minimum: 0.0001
      band:
        description: gap band forming the contact point [m]
        default: 0.001
        type: number
        exclusiveMinimum: 0
      smoothing_length:
        description: cut-off wavelength of the contact path smoothing along its arc length
          [m]
        default: 0.005
        type: number
        exclusiveMinimum: 0
      tangent_window:
        description: arc length of the tangent chord [m]
        default: 0.006
        type: number
        exclusiveMinimum: 0
  surface:
    description: the objects' principal curvatures and their normalisation
    default: {}
    type: object
    additionalProperties: false
    properties:
      estimator:
        description: 'sponge: curvature fitted within fit_radius of every point on area-uniform
          samples, the same whatever the tessellation; vertex: libigl''s fit at the mesh''s
          vertices over `radius` rings, interpolated between them (the paper''s)'
        default: sponge
        enum: [sponge, vertex]
      fit_radius:
        description: the sponge estimator's fit radius [sponge half-widths]
        default: 0.5
        type: number
        exclusiveMinimum: 0
        maximum: 10
      edge_reach:
        description: 'the maximum curvature is the largest within this distance of the point
          across the edge, as the sponge spans it; 0: at the point (the paper''s) [sponge
          half-widths]'
        default: 0.5
        type: number
        minimum: 0
        maximum: 10
      radius:
        description: the vertex estimator's fitting radius [rings of average edge length]
        default: 5
        type: integer
        minimum: 1
      bounds_quantile:
        description: normalise curvature by these quantiles of the object instead of its min
          and max (0, the paper's choice) [-]
        default: 0.0
        type: number
        minimum: 0
        exclusiveMaximum: 0.5
  paths:
    description: new surface paths (data/<ds>/paths/<object>/<path>.yaml) as tables
    default: {}
    type: object
    additionalProperties: false
    properties:
      spacing:
        description: point spacing along a new path [m]
        default: 0.001
        type: number
        minimum: 0.0001
      snap_tolerance:
        description: a path file's picked point must lie this close to the surface of its
          object, to whose closest point it is snapped [m]
        default: 0.005
        type: number
        exclusiveMinimum: 0
  model:
    description: the ProSIP model (paper Section V)
    default: {}
    type: object
    additionalProperties: false
    properties:
      features:
        description: 'basis input: mean curvature (paper), [kappa1, kappa2], or normalised
          time (the ProMP baseline)'
        default: mean
        enum: [mean, k1k2, phase]
      curvature:
        description: 'scale of the curvatures: normalised by each object''s min and max (the
          paper''s), or times the sponge''s half-width (the same for the same physical edge
          on any object)'
        default: tool
        enum: [object, tool]
      n_basis:
        description: RBFs per output dimension (at most 64)
        default: 8
        type: integer
        minimum: 1
        maximum: 64
      width_scale:
        description: RBF width in standard deviations of the feature [-]
        default: 0.5
        type: number
        exclusiveMinimum: 0
      k0:
        description: strength of the normal-inverse-Wishart prior [-]
        default: 1.0
        type: number
        exclusiveMinimum: 0
      mle_max_iter:
        description: EM iterations at most in the MLE phase
        default: 300
        type: integer
        minimum: 1
        maximum: 100000
      map_max_iter:
        description: EM iterations at most in the MAP phase (0 skips it)
        default: 100
        type: integer
        minimum: 0
        maximum: 100000
      tol:
        description: stop when the objective gains less than this per point [nats]
        default: 1.0e-06
        type: number
        minimum: 0
      eps_p:
        description: path uncertainty vector of eq. 10, one entry per y [m, m, m, -, -, -,
          rad]
        default: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        type: array
        items:
          type: number
          minimum: 0
      jitter:
        description: added to the diagonals of Sigma_z and Sigma_y in every M-step [units
          of y squared]
        default: 1.0e-10
        type: number
        minimum: 0
  conditioning:
    description: generating a motion on a path (paper V-C)
    default: {}
    type: object
    additionalProperties: false
    properties:
      aggregation:
        description: 'paper: all N + 1 sub-models weighted by likelihood (eq. 12); intent:
          the sub-model of the path''s declared series against the combined one'
        default: intent
        enum: [paper, intent]
  evaluation:
    description: leave-one-trial-out comparison of ProSIP with the baselines
    default: {}
    type: object
    additionalProperties: false
    properties:
      point_stride:
        description: score every k-th point of a held-out trial
        default: 10
        type: integer
        minimum: 1
      kernel:
        description: the kernel-regression baseline
        default: {}
        type: object
        additionalProperties: false
        properties:
          bandwidth:
            description: Gaussian kernel width in standard deviations of each input [-]
            default: 0.3
            type: number
            exclusiveMinimum: 0
          noise:
            description: variance added to the diagonal of the predictive covariance [m^2,
              -]
            default: 1.0e-08
            type: number
            minimum: 0
          max_kernel_elements:
            description: kernel values evaluated at once (8 bytes each); bounds the memory
            default: 8388608
            type: integer
            minimum: 1
  robot:
    description: planning the generated motions for the 9-DoF platform (the platform itself
      is in dataset.yaml)
    default: {}
    type: object
    additionalProperties: false
    properties:
      tcp_speed:
        description: 'TCP speed limit [m/s]; null: the median speed of the demonstrations'
        default: null
        type: [number, 'null']
        exclusiveMinimum: 0
      clearance:
        description: approach and retreat along the tool axis [m]
        default: 0.02
        type: number
        minimum: 0
      spacing:
        description: spacing of the approach and retreat poses [m]
        default: 0.001
        type: number
        minimum: 0.0001
        maximum: 0.01
      rate_hz:
        description: control rate of the trajectories [Hz]
        default: 500.0
        type: number
        minimum: 10.0
        maximum: 10000.0
      margin:
        description: fraction taken off every limit before timing [-]
        default: 0.0
        type: number
        minimum: 0
        exclusiveMaximum: 1
      max_joint_jump:
        description: largest joint change between neighbouring poses before it counts as an
          IK branch jump [rad, m]
        default: 0.25
        type: number
        exclusiveMinimum: 0
      rotation_smoothing:
        description: 'the tool''s rotation is smoothed along the path over this arc length
          (Gaussian sigma) before the IK; 0: as generated [m]'
        default: 0.005
        type: number
        minimum: 0
      axes_smoothing:
        description: 'the linear axes follow the TCP path smoothed over this arc length (Gaussian
          sigma), the arm takes the rest; 0: the IK moves every joint [m]'
        default: 0.1
        type: number
        minimum: 0
  simulation:
    description: the MuJoCo validation of every trajectory (paper V-D, VI-B.3)
    default: {}
    type: object
    additionalProperties: false
    properties:
      scene:
        description: the simulated scene
        default: {}
        type: object
        additionalProperties: false
        properties:
          timestep:
            description: simulation step [s]; at most half contact_solref[0]
            default: 0.002
            type: number
            minimum: 0.0001
          foam_modulus:
            description: 'the sponge foam''s compressive modulus [Pa]; null: dataset.yaml''s
              tool.foam_modulus, else 40 kPa'
            default: null
            type: [number, 'null']
            minimum: 1000.0
            maximum: 10000000.0
          foam_damping:
            description: damping of the whole face, each foam column its share [N s/m]
            default: 800.0
            type: number
            minimum: 0
          friction:
            description: Coulomb friction of the sponge on the object [-]
            default: 0.5
            type: number
            minimum: 0
            maximum: 2.0
          prism_depth:
            description: how far each face near the path is extruded inwards into a prism
              [m]
            default: 0.004
            type: number
            exclusiveMinimum: 0
          collision_tolerance:
            description: 'the faces near the path collide as the same surface coarsened to
              within this; 0: a prism per face [m]'
            default: 0.0002
            type: number
            minimum: 0
            maximum: 0.002
          max_prisms:
            description: refuse scenes with more prisms (compiling takes about 0.2 ms a prism)
            default: 50000
            type: integer
            minimum: 1
          pad_spheres:
            description: the sponge's cleaning face collides as this bed of spheres (along
              tool x, y)
            default: [6, 4]
            type: array
            items:
              type: integer
              minimum: 1
            minItems: 2
            maxItems: 2
          contact_solref:
            description: MuJoCo's contact (time constant [s], damping ratio [-])
            default: [0.004, 1.0]
            type: array
            items:
              type: number
              exclusiveMinimum: 0
            minItems: 2
            maxItems: 2
          axis_stiffness:
            description: position gain of the linear axes' servos [N/m]
            default: 100000.0
            type: number
            exclusiveMinimum: 0
          axis_damping:
            description: velocity gain of the linear axes' servos [N s/m]
            default: 5000.0
            type: number
            exclusiveMinimum: 0
      gains:
        description: the task-space impedance of the controller
        default: {}
        type: object
        additionalProperties: false
        properties:
          translation_stiffness:
            description: 'impedance along the tool x, y, z [N/m]: soft along the tool normal'
            default: [2000.0, 2000.0, 300.0]
            type: array
            items:
              type: number
              exclusiveMinimum: 0
            minItems: 3
            maxItems: 3
          rotation_stiffness:
            description: impedance about the tool x, y, z [N m/rad]
            default: [60.0, 60.0, 60.0]
            type: array
            items:
              type: number
              exclusiveMinimum: 0
            minItems: 3
            maxItems: 3
          damping_ratio:
            description: zeta of the task-space damping [-]
            default: 1.0
            type: number
            minimum: 0
          posture_stiffness:
            description: null-space pull towards the commanded joints [N m/rad]
            default: 10.0
            type: number
            minimum: 0
          posture_damping:
            description: null-space damping [N m s/rad]
            default: 0.5
            type: number
            minimum: 0
          acceleration_feedforward:
            description: add M qdd of the commanded motion to the torques
            default: true
            type: boolean
          force:
            description: force control along the contact normal, with a force to press
            default: {}
            type: object
            additionalProperties: false
            properties:
              touch_force:
                description: the sponge touches once it presses with this [N]
                default: 1.0
                type: number
                exclusiveMinimum: 0
              touchdown_rate:
                description: the force command moves at most this fast [N/s]
                default: 60.0
                type: number
                exclusiveMinimum: 0
              integral_gain:
                description: integral gain of the force error [1/s]
                default: 10.0
                type: number
                minimum: 0
              integral_limit:
                description: largest correction of the force integral [N]
                default: 10.0
                type: number
                minimum: 0
              damping_ratio:
                description: damping along the normal, against the pressed foam [-]
                default: 1.0
                type: number
                exclusiveMinimum: 0
              reach:
                description: past the commanded pose by this, the force law hands over to
                  the impedance [m]
                default: 0.01
                type: number
                exclusiveMinimum: 0
              filter_hz:
                description: low-pass corner of the sensed force [Hz]
                default: 50.0
                type: number
                exclusiveMinimum: 0
              friction_feedforward:
                description: push along the commanded sliding with this times the force command
                  [-]
                default: 0.5
                type: number
                minimum: 0
                maximum: 2.0
      prism_margin:
        description: faces within the sponge's half-diagonal plus this of the path are collidable
          prisms [m]
        default: 0.03
        type: number
        exclusiveMinimum: 0
      band_distance:
        description: the target band runs this far either side of the path [m]
        default: 0.005
        type: number
        exclusiveMinimum: 0
      contact_radius:
        description: a path point is in contact when, as the pad passes nearest it, the sponge
          touches and the point lies under its face within this of its plane [m]
        default: 0.005
        type: number
        exclusiveMinimum: 0
      clean_spacing:
        description: the cleaned surface is measured at samples no farther apart than this
          [m]
        default: 0.001
        type: number
        minimum: 0.0001
      clean_tolerance:
        description: a cleaned sample lies within this of the pad's face plane [m]
        default: 0.002
        type: number
        minimum: 0
      clean_pressure:
        description: a cell of the pad cleans where it presses at least this [Pa] (1.3 N spread
          flat over a 90 x 60 mm face is 240 Pa)
        default: 50.0
        type: number
        minimum: 0
      stray_margin:
        description: a sponge contact this far outside the commanded pad's face is a stray
          contact [m]
        default: 0.005
        type: number
        minimum: 0
      progress_every:
        description: simulation steps between progress updates
        default: 250
        type: integer
        minimum: 1
