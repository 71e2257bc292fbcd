"""Result tables: rows of plain values as CSV, Parquet (when pyarrow is importable) or Markdown.

Every file is written to a temporary name beside its target and renamed, so
a reader never sees half a table.
"""

from __future__ import annotations

import csv
import importlib.util
import io
import json
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from .._io import atomic_path, write_text
from ..errors import ParameterError

__all__ = ["TABLE_FORMATS", "cell", "has_parquet", "markdown_table", "write_table"]

TABLE_FORMATS = ("csv", "parquet")
"""File formats :func:`write_table` writes, by suffix."""


def has_parquet() -> bool:
    """Whether pyarrow is importable (Parquet output is then available)."""
    return importlib.util.find_spec("pyarrow") is not None


def cell(value: Any) -> Any:
    """A table cell: numbers, strings, booleans and None as they are; others as compact JSON.

    Examples
    --------
    >>> cell([0.02, 0.04]), cell({"kind": "energy"}), cell(3)
    ('[0.02,0.04]', '{"kind":"energy"}', 3)
    """
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if hasattr(value, "item") and callable(value.item):  # numpy scalars
        return value.item()
    return json.dumps(value, separators=(",", ":"), sort_keys=True)


def _csv_text(rows: Sequence[Mapping[str, Any]], columns: Sequence[str]) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        out = []
        for col in columns:
            v = cell(row.get(col))
            if v is None or (isinstance(v, float) and math.isnan(v)):
                out.append("")
            elif isinstance(v, float):
                out.append(repr(v))  # round-trips exactly
            else:
                out.append(v)
        writer.writerow(out)
    return buf.getvalue()


def write_table(
    rows: Sequence[Mapping[str, Any]], columns: Sequence[str], path: str | os.PathLike[str]
) -> Path:
    """Write ``rows`` (mappings) with ``columns`` to ``path``, atomically.

    Parameters
    ----------
    rows : sequence of mapping
        Missing keys become empty cells (CSV) or nulls (Parquet).
    columns : sequence of str
        Column order.
    path : path
        ``.csv`` or ``.parquet`` (which needs pyarrow).

    Raises
    ------
    ValueError
        For another suffix.
    ModuleNotFoundError
        For ``.parquet`` without pyarrow.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = write_table([{"a": 1, "b": 0.5}, {"a": 2}], ["a", "b"], pathlib.Path(d) / "t.csv")
    ...     p.read_text()
    'a,b\\n1,0.5\\n2,\\n'
    """
    target = Path(path)
    suffix = target.suffix.lstrip(".").lower()
    if suffix == "csv":
        write_text(target, _csv_text(rows, columns))
    elif suffix == "parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq

        table = pa.Table.from_pylist(
            [{c: cell(r.get(c)) for c in columns} for r in rows], schema=None
        )
        with atomic_path(target) as tmp:
            pq.write_table(table, tmp)
    else:
        raise ParameterError(
            f"table format must be one of {TABLE_FORMATS} (by suffix), got {path!s}"
        )
    return target


def markdown_table(header: Sequence[str], body: Sequence[Sequence[Any]]) -> str:
    """A GitHub-flavoured Markdown table (first column left-aligned, the rest right).

    Examples
    --------
    >>> print(markdown_table(["policy", "x"], [["paper", "0.5"]]))
    | policy | x |
    | :-- | --: |
    | paper | 0.5 |
    """
    lines = ["| " + " | ".join(str(h) for h in header) + " |",
             "| " + " | ".join([":--"] + ["--:"] * (len(header) - 1)) + " |"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in body]
    return "\n".join(lines)
