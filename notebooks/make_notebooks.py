"""Write the notebooks of this folder and fill in the outputs that nbval checks.

Usage (from the repository root)::

    python notebooks/make_notebooks.py          # every notebook
    python notebooks/make_notebooks.py 02 03    # those whose names start so

Each notebook is built from the cell lists in ``notebooks/_cells/``, run
top to bottom headless with nbclient, and saved with every output stripped
except those of cells whose first line is ``# NBVAL_CHECK_OUTPUT`` (what
``pytest --nbval-lax notebooks/`` compares).  Rerun this after a change to
the algorithm moves a checked number.  While others edit the working tree,
run it against the committed code instead::

    git archive HEAD | tar -x -C /tmp/base   # an empty /tmp/base
    PYTHONPATH=/tmp/base python notebooks/make_notebooks.py
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
CHECK = "# NBVAL_CHECK_OUTPUT"


def parse_cells(text: str) -> list[tuple[str, str]]:
    """Split a cell file into (kind, source): cells start with '## md' or '## code' lines."""
    cells: list[tuple[str, list[str]]] = []
    for line in text.splitlines():
        if line in ("## md", "## code"):
            cells.append((line[3:], []))
        elif cells:
            cells[-1][1].append(line)
        elif line.strip():
            raise ValueError(f"text before the first cell marker: {line!r}")
    return [(kind, "\n".join(lines).strip("\n")) for kind, lines in cells]


def build(name: str, cells: list[tuple[str, str]]):
    import nbformat

    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {
        "display_name": "Python 3",
        "language": "python",
        "name": "python3",
    }
    nb.metadata["language_info"] = {"name": "python"}
    for kind, source in cells:
        if kind == "md":
            nb.cells.append(nbformat.v4.new_markdown_cell(source))
        else:
            nb.cells.append(nbformat.v4.new_code_cell(source))
    for k, cell in enumerate(nb.cells):
        cell["id"] = f"{name[:2]}-{k:02d}"
    return nb


def strip(nb) -> None:
    """Keep outputs only where nbval checks them, and no widget state or timings.

    A checked cell keeps an execution count (nbval treats a cell without one
    as unrun and refuses its outputs); counts are renumbered 1, 2, ...
    """
    count = 0
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        cell.metadata = {}
        if not cell.source.startswith(CHECK):
            cell.outputs = []
            cell.execution_count = None
            continue
        count += 1
        cell.execution_count = count
        for out in cell.outputs:
            if "execution_count" in out:
                out["execution_count"] = count
    nb.metadata.pop("widgets", None)


def make(path: Path) -> float:
    import nbformat
    from nbclient import NotebookClient

    name = path.stem
    nb = build(name, parse_cells(path.read_text(encoding="utf-8")))
    os.environ.setdefault("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    t0 = time.perf_counter()
    NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(HERE)}}
    ).execute()
    seconds = time.perf_counter() - t0
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            if out.get("output_type") == "error":
                raise RuntimeError(f"{name}: {out['ename']}: {out['evalue']}")
    strip(nb)
    nbformat.write(nb, HERE / f"{name}.ipynb")
    return seconds


def main(argv: list[str]) -> int:
    sources = sorted((HERE / "_cells").glob("*.txt"))
    if argv:
        sources = [s for s in sources if any(s.stem.startswith(a) for a in argv)]
    for src in sources:
        seconds = make(src)
        print(f"{src.stem}.ipynb: executed in {seconds:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
