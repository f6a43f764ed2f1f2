"""A DH table with its fixed ends (:class:`DHTable`), as :func:`urdfkin.to_dh` returns it, and its text views.

Rows (θ_offset, d, a, α) in metres and radians as :func:`urdfkin.from_dh` takes them; the conventions
that fix every number are in :mod:`urdfkin.dh_extract`.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass, field

import numpy as np

from urdfkin.chain import Chain
from urdfkin.dh import A, ALPHA, D, THETA, from_dh
from urdfkin.text import markdown_text


@dataclass
class DHTable:
    """A DH table with its fixed ends: T(q) = base · A_1(q_1) ⋯ A_n(q_n) · tool (see :mod:`urdfkin.dh`).

    params: (n, 4) rows (θ_offset, d, a, α), metres and radians, as :func:`urdfkin.from_dh` takes them
        (modified: a, α of row j are a_{j−1}, α_{j−1}).
    convention: "standard" or "modified"; joint_types: n letters "R"/"P"; base, tool: (4, 4).
    joint_names, lower, upper, name: carried over from the chain (q is unchanged, so are its limits).
    relations: n − 1 words, how axes j, j + 1 were treated ("skew", "intersecting", "parallel",
        "coincident"); notes: facts worth knowing (nearly parallel pairs, how they were taken, the error);
    measured_error: where nearly parallel pairs forced a choice, the FK error (m, largest entry of the
        4×4 difference) of this table measured at q = 0 and ``dh_extract.DECISION_SAMPLES`` configurations;
        else None.
    """

    params: np.ndarray
    convention: str
    joint_types: str
    base: np.ndarray
    tool: np.ndarray
    joint_names: list[str] = field(default_factory=list)
    lower: np.ndarray | None = None
    upper: np.ndarray | None = None
    name: str = "dh"
    relations: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    measured_error: float | None = None

    def to_chain(self) -> Chain:
        """The table as a :class:`Chain` (:func:`urdfkin.from_dh`), same joint names and limits."""
        return from_dh(self.params, convention=self.convention, joint_types=self.joint_types, base=self.base,
                       tool=self.tool, joint_names=self.joint_names or None, lower=self.lower, upper=self.upper,
                       name=self.name)

    @property
    def column_names(self) -> tuple[str, str, str, str]:
        """The tutorial's names of the four columns for this convention."""
        if self.convention == "modified":
            return ("θ_j", "d_j", "a_{j-1}", "α_{j-1}")
        return ("θ_j", "d_j", "a_j", "α_j")

    def rows(self, degrees: bool = False) -> list[dict]:
        """One dict per joint: j (from 1), joint, type, theta, d, a, alpha (angles in degrees if asked)."""
        out = []
        for j, (row, kind) in enumerate(zip(self.params, self.joint_types)):
            theta, alpha = (np.degrees(row[THETA]), np.degrees(row[ALPHA])) if degrees else (row[THETA], row[ALPHA])
            name = self.joint_names[j] if j < len(self.joint_names) else f"joint{j + 1}"
            out.append({"j": j + 1, "joint": name, "type": kind, "variable": "theta" if kind == "R" else "d",
                        "theta": float(theta), "d": float(row[D]), "a": float(row[A]), "alpha": float(alpha)})
        return out

    def to_dict(self, degrees: bool = False) -> dict:
        """JSON-ready: convention, angle unit, column names, rows, base, tool, relations, notes."""
        return {"robot": self.name, "convention": self.convention, "angles": "deg" if degrees else "rad",
                "columns": list(self.column_names), "joint_types": self.joint_types,
                "rows": self.rows(degrees), "base": self.base.tolist(), "tool": self.tool.tolist(),
                "relations": list(self.relations), "notes": list(self.notes), "measured_error": self.measured_error}

    def csv(self, degrees: bool = False) -> str:
        """The rows as CSV (header j,joint,type,variable,theta,d,a,alpha); base and tool are not included."""
        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, fieldnames=["j", "joint", "type", "variable", "theta", "d", "a", "alpha"],
                                lineterminator="\n")
        writer.writeheader()
        for row in self.rows(degrees):
            writer.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()})
        return buffer.getvalue()

    def markdown(self, degrees: bool = False) -> str:
        """The table in Markdown (:func:`markdown`)."""
        return markdown(self.to_dict(degrees))


def markdown(table: dict) -> str:
    """A DH table in Markdown from :meth:`DHTable.to_dict`: the tutorial's column names, the variable q_j
    written into θ (revolute) or d (prismatic), then base and tool as 4×4 matrices and the notes."""
    unit = "°" if table["angles"] == "deg" else "rad"
    th, d, a, al = table["columns"]
    modified = table["convention"] == "modified"
    lines = [f"{markdown_text(table['robot'])}, {table['convention']} DH convention "
             f"({'proximal, Craig' if modified else 'distal'}); metres, angles in {unit}.", "",
             f"| j | joint | {th} | {d} (m) | {a} (m) | {al} ({unit}) |", "| ---: | --- | --- | --- | ---: | ---: |"]
    for row in table["rows"]:
        theta, dist = _number(row["theta"]), _number(row["d"])
        if row["type"] == "R":
            theta = _with_variable(row["j"], row["theta"])
        else:
            dist = _with_variable(row["j"], row["d"])
        lines.append(f"| {row['j']} | {markdown_text(row['joint'])} | {theta} | {dist} | {_number(row['a'])} | "
                     f"{_number(row['alpha'])} |")
    lines += ["", "T(q) = base · A_1(q_1) ⋯ A_n(q_n) · tool, with", "", "```", "base ="]
    lines += [_matrix_row(r) for r in table["base"]] + ["tool ="] + [_matrix_row(r) for r in table["tool"]] + ["```"]
    lines += [f"- {markdown_text(note)}" for note in table["notes"]]
    return "\n".join(lines)


def _with_variable(j: int, offset: float) -> str:
    """"q3", "q3 + 90", "q3 − 0.25": the joint variable and the table's constant."""
    if offset == 0:
        return f"q{j}"
    return f"q{j} {'−' if offset < 0 else '+'} {_number(abs(offset))}"


def _number(x: float) -> str:
    return "0" if x == 0 else f"{x:.6g}"


def _matrix_row(row) -> str:
    return "  [" + ", ".join(f"{x + 0.0: .6f}" for x in row) + "]"  # + 0.0: no "-0.000000"
