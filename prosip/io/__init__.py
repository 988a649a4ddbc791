"""File formats, and nothing else: Parquet tables with their schema, provenance and metadata
(whole, or partitioned by trial), meshes, YAML checked against a schema, JSON, array records
with a checksummed sidecar, curvature files, tracking exports (one module per format), and
atomic writes. No module here knows a stage."""
