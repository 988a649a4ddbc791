# prosip workflow configuration. Every setting's default, range and description (with its unit)
# lives in its settings dataclass (prosip/cli/config.py: WorkflowConfig and the section classes it
# names), which the Snakefile reads this file into; a setting left out here takes its default.
# workflow/schemas/config.schema.yaml lists them all, generated from the dataclasses by
#   prosip config-schema --out workflow/schemas/config.schema.yaml
# Override on the command line, e.g.
#   snakemake --cores all --config dataset=data/mylab
dataset: data/demo

# The demo world (a simulated lab; see README): when `dataset` is this folder, the first rule
# builds it with `prosip synth`. Any other dataset folder is read as it is.
demo: data/demo

# Where the models come from: null trains them on the dataset's own demonstrations; a dataset
# folder (e.g. data/demo) trains them on that dataset's first; any other folder is read as a
# folder of sub-model files (<name>.npz + <name>.json, e.g. a copy of results/demo/models).
models: null

synth:
  seed: 7
  trials: [12, 11, 11, 11]
  rate_hz: 240.0
  length_units: Millimeters

filter:
  max_gap_s: 0.1
  cutoff_hz: 12.0
  order: 3
  target_rate_hz: 200.0
  min_part_s: 0.5

segmentation:
  enter: -0.0001
  leave: 0.0001
  min_phase_s: 0.2
  radius: 0.02
  spacing: 0.002

projection:
  radius: 0.02
  spacing: 0.0015
  band: 0.001
  smoothing_length: 0.005
  tangent_window: 0.006

# Curvature at the sponge's scale (estimator: sponge, fitted within fit_radius sponge half-widths
# of every point: the same whatever the mesh's tessellation, low-poly CAD models included), or
# the paper's reading at the mesh's own vertices (estimator: vertex, libigl over `radius` rings).
# The maximum curvature is the largest within edge_reach half-widths across the edge (0: at the
# contact point, the paper's).
surface:
  estimator: sponge
  fit_radius: 0.5
  edge_reach: 0.5
  radius: 5
  bounds_quantile: 0.0

# New surface paths (data/<ds>/paths/<object>/<path>.yaml) are resampled at this spacing [m].
paths:
  spacing: 0.001
  snap_tolerance: 0.005

# The ProSIP model (paper Section V); see workflow/schemas/config.schema.yaml.
model:
  features: mean
  # object: curvature normalised by each object's min and max (the paper); tool: curvature times
  # the sponge's half-width, the same for the same physical edge on any object (README, model).
  curvature: tool
  n_basis: 8
  width_scale: 0.5
  k0: 1.0
  mle_max_iter: 300
  map_max_iter: 100
  tol: 1.0e-06
  eps_p: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  jitter: 1.0e-10

# Generating a motion on a path: intent weighs the sub-model of the path's declared series
# against the combined one; paper weighs all N + 1 by their likelihood (eq. 12).
conditioning:
  aggregation: intent

# Leave-one-trial-out comparison of ProSIP with the other methods (prosip.model.methods).
evaluation:
  point_stride: 10
  kernel:
    bandwidth: 0.3
    noise: 1.0e-08
    max_kernel_elements: 8388608

# Robot execution (paper V-D): IK and TOPP-RA timing for the platform described in dataset.yaml.
robot:
  tcp_speed: null
  clearance: 0.02
  spacing: 0.001
  rate_hz: 500.0
  margin: 0.0
  max_joint_jump: 0.25
  # ripples of the tool's rotation a few mm long stop the timing at every one: smoothed out
  rotation_smoothing: 0.005
  # the linear axes (1 m/s^2) follow the TCP path smoothed over this; the arm takes the bends
  axes_smoothing: 0.1

# The MuJoCo validation of every trajectory: compliant sponge, task-space impedance in the tool
# frame (soft along its z), the object's faces near the path as prisms.
simulation:
  band_distance: 0.005
  prism_margin: 0.03
  contact_radius: 0.005
  # the cleaned surface: samples no farther apart than clean_spacing, under the pad's face,
  # within clean_tolerance of a pressing cell's compressed face or between it and the
  # uncompressed face (where the foam wraps an edge), where the cell presses clean_pressure [Pa]
  clean_spacing: 0.001
  clean_tolerance: 0.002
  clean_pressure: 50.0
  stray_margin: 0.005
  scene:
    timestep: 0.002
    # the sponge's foam [Pa]; null: dataset.yaml's tool.foam_modulus (else 40 kPa). Each of the
    # pad's 6 x 4 columns springs back with modulus x its share of the face / the thickness.
    foam_modulus: null
    friction: 0.5
    # the faces near the path collide as the same surface coarsened to within 0.2 mm (a prism
    # each merged face): on the demo sink 31k faces become 1.4k prisms; 0: a prism per face
    collision_tolerance: 0.0002
  gains:
    translation_stiffness: [2000.0, 2000.0, 300.0]
    rotation_stiffness: [60.0, 60.0, 60.0]
    # where the trajectory has a normal force to press with (f_n, learned from the F/T
    # sensor): force control along the contact normal once the sponge touches
    force:
      touch_force: 1.0
      touchdown_rate: 60.0
      integral_gain: 10.0
      friction_feedforward: 0.5
