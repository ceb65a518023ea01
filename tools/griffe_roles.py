"""Griffe extension for the documentation site: the docstrings' Sphinx roles as API links.

The docstrings of this project are plain text with Sphinx-style roles
(:func:`name`, :mod:`sph2d.equations`, :class:`~sph2d.state.SPHParameters`, ...) and
reST literals (``sph2d.gauges.front_position``, ``text::`` before a code block).
mkdocstrings renders docstrings as Markdown, where a role would show as literal text.
This extension rewrites each role into an *optional* mkdocs-autorefs reference: a link
to the API anchor when the target is on the site, plain code otherwise (no warning, so
``mkdocs build --strict`` stays quiet about names the site does not render, such as
private helpers).

A dotted target that starts with one of the project's packages is taken as absolute;
any other name is looked up beside the documented object (its module, then its class).
A reST literal that is a dotted project name becomes such a link too, a prose line
ending in ``::`` ends in one colon (the Markdown code block follows by its indentation),
and brackets that Markdown would take for a link ("[-b, b] [m^2/s]", "[q[0], q[2]](t)")
get a zero-width space after the closing one.
"""
from __future__ import annotations

import re

import griffe

PACKAGES = ("analytic", "muddy_data", "sph2d", "sw1d", "verification")
ROLE = re.compile(r":(?:func|mod|class|meth|attr|data|obj|exc):`(~?)([\w.]+)(?:\(\))?`")
LITERAL = re.compile(r"``((?:%s)(?:\.[A-Za-z]\w*)+)``" % "|".join(PACKAGES))


def _identifier(obj, target: str) -> str:
    if target.split(".")[0] in PACKAGES:
        return target
    module = obj if obj.is_module else obj.module
    if obj.is_class and "." not in target:
        return f"{obj.path}.{target}"
    if obj.parent is not None and obj.parent.is_class and "." not in target \
            and target in obj.parent.members:
        return f"{obj.parent.path}.{target}"
    return f"{module.path}.{target}"


def _outside_code(line: str, change) -> str:
    """``change`` applied to the parts of ``line`` outside `code spans`."""
    parts = line.split("`")
    return "`".join(change(part) if k % 2 == 0 else part for k, part in enumerate(parts))


def _unlink(prose: str) -> str:
    """Brackets of plain text that Markdown would read as links: "[-b, b] [m^2/s]" (a
    reference link) and "[q[0], q[2]](t)" (an inline link)."""
    return re.sub(r"\](?!\(https?:)(?=\s?[\[(])", "]&#8203;", prose)


def rewrite_roles(obj, text: str) -> str:
    """``text`` with every Sphinx role replaced by an optional autorefs reference."""

    def replace(match):
        short, target = match.group(1), match.group(2)
        title = target.rsplit(".", 1)[-1] if short else target
        return (f'<autoref identifier="{_identifier(obj, target)}" optional>'
                f"<code>{title}</code></autoref>")

    text = ROLE.sub(replace, text)
    lines = []
    for line in text.split("\n"):
        if not line.startswith(" "):                   # prose, not an indented code block
            # ``sph2d.gauges.front_position``: a project name in a reST literal, linked too
            line = LITERAL.sub(lambda m: f'<autoref identifier="{m.group(1)}" optional>'
                                         f"<code>{m.group(1)}</code></autoref>", line)
            line = _outside_code(line, _unlink)
            # reST "text::" introduces the indented block below: plain ":" in Markdown
            if line.endswith("::") and not line.endswith(":::"):
                line = line[:-1]
        lines.append(line)
    return "\n".join(lines)


class SphinxRoles(griffe.Extension):
    """Rewrite the Sphinx roles of every docstring (see the module docstring)."""

    def on_package(self, *, pkg, **kwargs) -> None:
        """Once a package is loaded (its whole tree known), rewrite every docstring in it."""
        stack = [pkg]
        while stack:
            obj = stack.pop()
            if obj.docstring is not None:
                obj.docstring.value = rewrite_roles(obj, obj.docstring.value)
            stack.extend(member for member in obj.members.values() if not member.is_alias)
