"""The contracts between the stages, shared by every layer: column names and schemas (with the
table kinds), poses <-> pose columns, xi <-> transforms, the motion table, the metadata a stage
records for the next, and the provenance record. Pure functions and frozen dataclasses; nothing
here reads a file."""
