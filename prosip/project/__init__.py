"""The dataset-folder contract (DESIGN.md, input data contract): ``data/<ds>/dataset.yaml``, the
layout of ``data/<ds>`` and ``results/<ds>``, path files, and which mesh belongs to which object.
The CLI and the Snakemake rules both find every file through this package."""
