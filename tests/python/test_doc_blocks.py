"""Generated blocks of the hand-written documents (scripts/docblock.py): the block helper
itself, and the blocks whose source is committed (so that they can be checked without
rerunning the measurement)."""

import json

import pytest

import fmu_helpers
from auvcmg import crosstool as cross_check
from auvcmg import docblock

ROOT = fmu_helpers.REPO_ROOT


def test_replace_block_keeps_the_prose_and_rewrites_only_the_block():
    b, e = docblock.begin_marker("x"), docblock.end_marker("x")
    text = f"prose 1.5\n{b}\nold 2.5\n{e}\nmore prose 3.5\n"
    new = docblock.replace_block(text, "x", "new 4.5\n")
    assert new == f"prose 1.5\n{b}\nnew 4.5\n{e}\nmore prose 3.5\n"
    assert docblock.read_block(new, "x") == "new 4.5"
    assert docblock.replace_block(new, "x", "new 4.5") == new  # idempotent
    assert docblock.block_names(new) == ["x"]
    with pytest.raises(docblock.BlockError):
        docblock.replace_block(text, "y", "z")  # no such block: an error, never a silent no-op
    with pytest.raises(docblock.BlockError):
        docblock.replace_block(f"{b}\n", "x", "z")  # no end marker
    with pytest.raises(docblock.BlockError):
        docblock.replace_block(text + text, "x", "z")  # twice


def test_cross_tool_doc_shows_the_committed_references():
    """docs/CROSS-TOOL.md's figures are reference/cross_check.json's (a re-baseline without
    `--doc`, or a hand edit of the tables, fails here)."""
    doc = (ROOT / "docs" / "CROSS-TOOL.md").read_text()
    cc = json.loads((ROOT / "reference" / "cross_check.json").read_text())
    assert docblock.read_block(doc, cross_check.DOC_BLOCK) == cross_check.doc_tables(cc).strip("\n"), \
        "docs/CROSS-TOOL.md is not rendered from reference/cross_check.json: python scripts/cross_check.py --doc"
    # And an edited figure would be noticed: the block's first figure like `| 2.2e-11 |`,
    # its mantissa changed (found, not named: a re-baseline moves the figures).
    import re

    block = docblock.read_block(doc, cross_check.DOC_BLOCK)
    m = re.search(r"\| (\d)\.(\d)e-(\d+) \|", block)
    assert m, "no figure of the form d.de-NN in the CROSS-TOOL block"
    other = f"| {m.group(1)}.{(int(m.group(2)) + 1) % 10}e-{m.group(3)} |"
    edited = doc.replace(block, block.replace(m.group(0), other, 1), 1)
    assert edited != doc
    assert docblock.read_block(edited, cross_check.DOC_BLOCK) != cross_check.doc_tables(cc).strip("\n")
