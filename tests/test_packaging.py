"""The project's own files: pyproject, environment.yml, README, CI, light imports."""

from __future__ import annotations

import re
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _name(requirement: str) -> str:
    return re.split(r"[<>=!~\[ ;]", requirement.strip(), maxsplit=1)[0].lower()


def _yaml_dependencies(text: str) -> set[str]:
    """Package names listed in environment.yml (a tiny parser: the file is flat)."""
    names = set()
    body = text.split("dependencies:", 1)[1]
    for line in body.splitlines():
        m = re.match(r"^\s*-\s+([A-Za-z0-9_.\-]+)", line)
        if m and not line.strip().startswith("- -e") and m.group(1) not in ("pip",):
            names.add(_name(m.group(1)))
    return names


def test_environment_yml_names_what_pyproject_names():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    wanted = {_name(r) for r in project["dependencies"]}
    for reqs in project["optional-dependencies"].values():
        wanted |= {_name(r) for r in reqs if not r.startswith("nonobtuse")}
    listed = _yaml_dependencies((ROOT / "environment.yml").read_text())
    assert "python" in listed
    missing = wanted - listed
    assert not missing, f"environment.yml lacks {sorted(missing)}"
    extra = listed - wanted - {"python"}
    assert not extra, f"environment.yml names {sorted(extra)} that pyproject.toml does not"


def test_import_is_light():
    code = (
        "import sys, nonobtuse; "
        "heavy = [m for m in ('matplotlib', 'ipywidgets', 'pyvista', 'meshio', 'IPython') "
        "if m in sys.modules]; print(heavy)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_readme_opens_with_the_two_commands_and_ci_runs_the_second():
    readme = (ROOT / "README.md").read_text()
    block = re.search(r"```bash\n(.*?)```", readme, re.S).group(1)
    commands = [line for line in block.splitlines() if line and not line.startswith("#")]
    assert len(commands) == 2
    assert "nonobtuse" in commands[0] and "pip install" in commands[0]
    assert commands[1] in (ROOT / ".ci" / "run").read_text()


def test_public_api():
    import nonobtuse

    for name in ("Region", "pack", "triangulate", "verify", "steps", "InvalidRegionError"):
        assert hasattr(nonobtuse, name)
    assert callable(nonobtuse.verify) and issubclass(nonobtuse.InvalidRegionError, ValueError)
