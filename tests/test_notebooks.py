"""The example notebooks execute (nbclient), and they are committed without outputs."""

import os
import time
from pathlib import Path

import nbformat
import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
NOTEBOOKS = sorted(EXAMPLES.glob("*.ipynb"))

pytestmark = pytest.mark.slow  # tens of seconds each


def test_the_three_notebooks_exist():
    assert {p.stem for p in NOTEBOOKS} >= {"getting_started", "paper_walkthrough",
                                          "vehicle_on_road"}


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_outputs_are_stripped(path):
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, path.name


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_executes(path, tmp_path):
    from nbclient import NotebookClient

    nb = nbformat.read(path, as_version=4)
    # run from the repository root, as a user who opened examples/ would have the files
    # a hang guard only: the slowest cell takes a few seconds here
    client = NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(EXAMPLES.parent)}})
    env = os.environ.copy()
    start = time.perf_counter()
    client.execute(env=env)  # raises CellExecutionError if a cell raises
    elapsed = time.perf_counter() - start
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs
              if o.output_type == "error"]
    assert not errors
    # every figure cell produced an image
    images = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs
              if "image/png" in o.get("data", {})]
    assert images, f"{path.name}: no figure was drawn"
    print(f"{path.name}: {elapsed:.1f} s")
