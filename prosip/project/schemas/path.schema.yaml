$schema: "https://json-schema.org/draft/2020-12/schema"
title: prosip path file (data/<ds>/paths/<object>/<path>.yaml)
description: >-
  A path on one object, given as the points it runs through (object frame, the mesh file's
  units), as picked vertex ids (the file's own ids), or as the path of another object with the
  same vertex and face ids.
type: object
required: [series]
additionalProperties: false
oneOf:
  - required: [points]
  - required: [vertices]
  - required: [transfer]
properties:
  description: {type: string}
  series:
    description: the demonstration style the path is meant to be cleaned in
    type: string
    minLength: 1
  points:
    description: points on this object (object frame, the mesh file's units), in the order the path runs through them; each is snapped to the closest point of the surface (within paths.snap_tolerance), and the path between them follows the surface
    type: array
    minItems: 2
    items: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
  vertices:
    description: picked vertex ids on this object (the file's own, 0-based), in the order the path runs through them
    type: array
    minItems: 2
    items: {type: integer, minimum: 0}
  transfer:
    description: <object>/<path> of the path on another object with the same vertex/face ids
    type: string
    pattern: "^[A-Za-z0-9_.-]+/[A-Za-z0-9_.-]+$"
  follow:
    description: how the path runs between its points or vertices, geodesic (the default) the shortest way over the surface, ridge along the crest of the edge they lie on (the line of largest curvature, fitted within surface.fit_radius sponge half-widths); not for a transferred path, which runs as its source does
    enum: [geodesic, ridge]
    default: geodesic
# A transferred path is its source's polyline carried over: how it runs is the source's to say.
dependentSchemas:
  transfer: {not: {required: [follow]}}
