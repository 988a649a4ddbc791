"""Reading a Qualisys QTM 6-DoF TSV export.

The file has ``KEY<TAB>value`` lines, a row of field names, then per body the fields X, Y, Z
[mm], three Euler angles [deg], Residual and Rot[0..8] (the rotation matrix, column-major),
followed by an empty separator field. An occluded frame is all zeros with Residual -1. There is
no time column: frames are 1/FREQUENCY apart.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from prosip.errors import InputFormatError
from prosip.geometry.rotations import quat_from_matrix
from prosip.io.tracking.assets import describe_assets, select_body
from prosip.io.tracking.cells import finite_rows, head_lines, positive_float, read_cells
from prosip.io.tracking.frames import LENGTH_UNITS, Poses, check_near_one

__all__ = ["read_qtm"]

_QTM_KEY = re.compile(r"([A-Z][A-Z0-9_]*)\t([^\n]*)(?:\n|$)")
_QTM_FIELDS = ("X", "Y", "Z", *(f"Rot[{i}]" for i in range(9)), "Residual")


@dataclass(frozen=True)
class _QtmHeader:
    """The header of a QTM TSV.

    Attributes:
        keys: the values of each ``KEY<TAB>value...`` line.
        fields: the field names of one body (``X``, ``Y``, ..., ``Rot[8]``).
        width: number of fields of the first data row.
        data_line: 1-based line of the first data row.
        data: the text from that row on.
    """

    keys: dict[str, list[str]]
    fields: list[str]
    width: int
    data_line: int
    data: str


def read_qtm(path: Path, text: str, rigid_body: str | None) -> Poses:
    """Poses of one body of a QTM 6-DoF TSV export."""
    header = _parse_qtm_header(text)
    included = header.keys.get("DATA_INCLUDED", [""])[0]
    if included != "6D":
        markers = header.keys.get("MARKER_NAMES", [])
        assets = describe_assets(["Marker"] * len(markers), markers)
        raise InputFormatError(
            f"QTM TSV with DATA_INCLUDED {included!r} is not a 6-DoF export: "
            f"no rigid body found; assets seen: {assets}",
            path=path,
        )
    rate = positive_float(path, header.keys.get("FREQUENCY", [""])[0], "FREQUENCY", None)
    bodies = header.keys.get("BODY_NAMES", [])
    body = select_body(path, bodies, rigid_body, "no assets")
    numbers = [k + 1 for k, name in enumerate(bodies) if name == body]
    if len(numbers) > 1:
        raise InputFormatError(
            f"{len(numbers)} rigid bodies are named {body!r} (bodies "
            f"{', '.join(map(str, numbers))} of BODY_NAMES): rename them in QTM and export again",
            path=path,
        )
    columns = _qtm_columns(path, header, bodies.index(body), len(bodies))
    labels = [f"{body} {field}" for field in _QTM_FIELDS]
    values = read_cells(path, header.data, "\t", header.width, columns, labels, header.data_line)
    # QTM marks a frame in which it could not fit the body with Residual -1.
    valid = finite_rows(values) & (values[:, -1] != -1.0)
    # Rot[0..8] is column-major; occluded frames get the identity until they are blanked.
    matrices = np.where(
        valid[:, None, None], values[:, 3:12].reshape(-1, 3, 3).transpose(0, 2, 1), np.eye(3)
    )
    check_near_one(
        path, np.linalg.det(matrices), valid, header.data_line, "rotation matrix determinant"
    )
    return Poses(
        t=np.arange(len(values)) / rate,
        p=values[:, :3] * LENGTH_UNITS["Millimeters"],
        q=quat_from_matrix(matrices),
        valid=valid,
        first_line=header.data_line,
        attrs={
            "rate_hz": rate,
            "rigid_body": body,
            "source_format": "qtm-6d-tsv",
            "length_units": "Millimeters",
        },
    )


def _parse_qtm_header(text: str) -> _QtmHeader:
    """The ``KEY<TAB>value`` lines, the field-name row and the data part of a QTM TSV."""
    keys: dict[str, list[str]] = {}
    position = 0
    line_count = 0
    while match := _QTM_KEY.match(text, position):
        keys[match.group(1)] = match.group(2).rstrip("\r\t").split("\t")
        position = match.end()
        line_count += 1
    field_line, _, data = text[position:].partition("\n")
    return _QtmHeader(
        keys=keys,
        fields=[field.strip() for field in field_line.rstrip("\r").split("\t")],
        width=len(head_lines(data, 1)[0].split("\t")),
        data_line=line_count + 2,
        data=data,
    )


def _qtm_columns(path: Path, header: _QtmHeader, index: int, n_bodies: int) -> list[int]:
    """Indices of the ``_QTM_FIELDS`` of body number ``index`` of ``n_bodies``."""
    missing = [field for field in _QTM_FIELDS if field not in header.fields]
    if missing:
        raise InputFormatError(
            f"missing columns in the QTM field row: {', '.join(missing)}",
            path=path,
            row=header.data_line - 1,
        )
    n_fields = len(header.fields)
    # QTM writes an empty separator field after each body; accept rows without it as well.
    strides = {n_bodies * n_fields: n_fields, n_bodies * (n_fields + 1): n_fields + 1}
    if header.width not in strides:
        raise InputFormatError(
            f"data rows have {header.width} fields, but {n_bodies} bodies of {n_fields} fields "
            f"need {' or '.join(map(str, strides))}",
            path=path,
            row=header.data_line,
        )
    offset = index * strides[header.width]
    return [offset + header.fields.index(field) for field in _QTM_FIELDS]
