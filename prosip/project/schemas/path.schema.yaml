$schema: "https://json-schema.org/draft/2020-12/schema"
title: prosip path file (data/<ds>/paths/<object>/<path>.yaml)
description: >-
  A path on one object, given as picked vertex ids the path runs through, or as the path of
  another object with the same vertex and face ids.
type: object
required: [series]
additionalProperties: false
oneOf:
  - required: [vertices]
  - required: [transfer]
properties:
  description: {type: string}
  series:
    description: the demonstration style the path is meant to be cleaned in
    type: string
    minLength: 1
  vertices:
    description: picked vertex ids on this object, in the order the path runs through them
    type: array
    minItems: 2
    items: {type: integer, minimum: 0}
  transfer:
    description: <object>/<path> of the path on another object with the same vertex/face ids
    type: string
    pattern: "^[A-Za-z0-9_.-]+/[A-Za-z0-9_.-]+$"
