"""Reading and writing every file of prosip: tracking exports, tables, meshes, models."""
