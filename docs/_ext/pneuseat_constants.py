"""Sphinx extension: the tables of pneuseat's registries (CONTROLLERS, SIGNALS, METRICS, INPUT_CLASSES).

Written at build start into ``docs/_generated/constants/NAME.rst`` from the registries themselves, so the API
reference lists what the code accepts (never a copy that can drift); docs/api.rst includes them.
"""

from pathlib import Path


def _cell(text: object) -> str:
    """One cell of a list-table: one line, no RST markup taken from the text."""
    return str(text).replace("\n", " ").replace("*", r"\*").replace("`", r"\`").replace("|", r"\|")


def _table(header: list[str], rows: list[list[object]]) -> str:
    """An RST list-table (indented for the body of a ``data`` directive's include)."""
    widths = " ".join(["1"] * (len(header) - 1) + ["4"])
    lines = [".. list-table::", "   :header-rows: 1", f"   :widths: {widths}", ""]
    for row in [header, *rows]:
        lines.append(f"   * - {_cell(row[0])}")
        lines.extend(f"     - {_cell(c)}" for c in row[1:])
    return "\n".join(lines) + "\n"


def tables() -> dict[str, str]:
    """Registry name -> its RST table."""
    import pneuseat as ps

    return {
        "CONTROLLERS": _table(["name", "kernel code"], [[f"``{k}``", v] for k, v in ps.CONTROLLERS.items()]),
        "SIGNALS": _table(["name", "unit", "meaning"], [[f"``{k}``", u, m] for k, (u, m) in ps.SIGNALS.items()]),
        "METRICS": _table(
            ["name", "unit", "description"], [[f"``{k}``", m.unit, m.description] for k, m in ps.METRICS.items()]
        ),
        "INPUT_CLASSES": _table(
            ["name", "standard", "machines"],
            [[f"``{k}``", c.standard, c.machines] for k, c in ps.INPUT_CLASSES.items()],
        ),
    }


def write_tables(app) -> None:
    """Write every table under the source folder's ``_generated/constants/`` (``builder-inited``)."""
    out = Path(app.srcdir) / "_generated" / "constants"
    out.mkdir(parents=True, exist_ok=True)
    for name, text in tables().items():
        path = out / f"{name}.rst"
        if not path.exists() or path.read_text(encoding="utf-8") != text:  # unchanged files keep their mtime
            path.write_text(text, encoding="utf-8")


def setup(app):
    """Register the ``builder-inited`` hook."""
    app.connect("builder-inited", write_tables)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
