$schema: "https://json-schema.org/draft/2020-12/schema"
title: prosip dataset description (data/<ds>/dataset.yaml)
type: object
description: >-
  The objects and the tool are always described; the fields that only describe demonstrations
  (rigid_body, training_object, sessions, tool.T_body_tool) are required with `series`.
required: [name, tool, objects]
additionalProperties: false
dependentRequired:
  series: [rigid_body, training_object, sessions]
dependentSchemas:
  series:
    properties:
      tool: {required: [T_body_tool]}
$defs:
  pose:
    type: object
    description: a rigid transform; quaternion scalar first
    required: [position, quaternion_wxyz]
    additionalProperties: false
    properties:
      position: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
      quaternion_wxyz: {type: array, items: {type: number}, minItems: 4, maxItems: 4}
properties:
  name: {type: string, pattern: "^[A-Za-z0-9_.-]+$"}
  description: {type: string}
  generator: {type: string, description: "set by `prosip synth`; marks a generated dataset"}
  rigid_body: {type: string, description: name of the sponge's rigid body in the tracking exports}
  training_object: {type: string}
  tool:
    type: object
    required: [sponge_size]
    additionalProperties: false
    properties:
      sponge_size:
        description: sponge box length (TCP x), width (y), thickness (z) [m]
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 3
        maxItems: 3
      T_body_tool: {$ref: "#/$defs/pose"}
      T_tool_sensor:
        $ref: "#/$defs/pose"
        description: >-
          the force/torque sensor's frame in the TCP's (needed by the demonstrations' force
          exports, demos/<series>/<trial>.ft.csv)
      foam_modulus:
        type: number
        minimum: 1000
        maximum: 10000000
        description: >-
          the sponge foam's compressive modulus [Pa] (kitchen sponges 1e4-1e5; a value in kPa
          is below the minimum)
      marker_offsets:
        type: array
        items: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
  sessions:
    description: calibration of each recording session
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      required: [T_object_tracking]
      additionalProperties: false
      properties:
        T_object_tracking: {$ref: "#/$defs/pose"}
  objects:
    description: >-
      mesh file of each object, relative to the dataset folder: its path (metres), or its path
      with the length unit of the file and, for models exported at an arbitrary scale, a factor
    type: object
    minProperties: 1
    additionalProperties:
      oneOf:
        - {type: string}
        - type: object
          required: [file]
          additionalProperties: false
          properties:
            file: {type: string}
            units: {enum: [m, cm, mm], default: m, description: "the length unit of the file"}
            scale: {type: number, exclusiveMinimum: 0, default: 1.0, description: "a factor on top of the unit, for models exported at an arbitrary scale"}
  series:
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      required: [object, session]
      additionalProperties: false
      properties:
        description: {type: string}
        object: {type: string}
        session: {type: string}
  truth:
    description: folder of noise-free poses (the demo world only)
    type: string
  robot:
    description: the 9-DoF platform (two linear axes + KUKA LBR iiwa 14) and where the objects are
    type: object
    additionalProperties: false
    properties:
      gantry:
        description: the two linear axes (not published; defaults +-1 m, 0.5 m/s, 1 m/s^2, 20 kg)
        type: object
        additionalProperties: false
        properties:
          travel: {type: number, exclusiveMinimum: 0, description: "+- travel of each axis [m]"}
          velocity: {type: number, exclusiveMinimum: 0, description: "[m/s]"}
          acceleration: {type: number, exclusiveMinimum: 0, description: "[m/s^2]"}
          carriage_mass: {type: number, exclusiveMinimum: 0, description: "[kg]"}
          force: {type: number, exclusiveMinimum: 0, description: "drive force limit [N]"}
      arm_mount:
        description: position of the arm base on the y carriage [m]
        type: array
        items: {type: number}
        minItems: 3
        maxItems: 3
      holder:
        description: mounting plate on the flange; the sponge box below it has tool.sponge_size
        type: object
        additionalProperties: false
        properties:
          plate_radius: {type: number, exclusiveMinimum: 0, description: "[m]"}
          plate_thickness: {type: number, exclusiveMinimum: 0, description: "[m]"}
          plate_mass: {type: number, exclusiveMinimum: 0, description: "[kg]"}
          sponge_mass: {type: number, exclusiveMinimum: 0, description: "[kg]"}
      objects:
        description: T_robot_object, the pose of each object in the robot base frame R
        type: object
        additionalProperties: {$ref: "#/$defs/pose"}
