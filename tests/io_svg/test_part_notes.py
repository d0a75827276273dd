"""The matching's notes, one clause per kind of change (io_svg.part_notes)."""

from __future__ import annotations

from click.testing import CliRunner

from io_svg.part_notes import summarised
from regmorph_cli.main import main

HEAD = '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 40 40">'


def test_clauses_alike_are_one_and_others_stay_in_order():
    texts = ["source subpaths 13 and 0 merge into target subpath 0",
             "target subpath 1 grows with subpath 0",
             "source subpaths 13 and 1 merge into target subpath 0",
             "source subpath 3 splits into target subpaths 11 and 0",
             "source subpath 3 splits into target subpaths 11 and 2",
             "source subpath 5 (an island in hole 4) shrinks away inside target subpath 2",
             "target subpath 9 is born from source subpath 0 (the partner of its nearest neighbour)",
             "target subpath 10 is born from source subpath 0 (the partner of its nearest neighbour)",
             "source subpath 6 shrinks away into its own centre",
             "source subpath 7 shrinks away into its own centre"]
    assert summarised(texts) == [
        "source subpaths 13, 0 and 1 merge into target subpath 0",
        "target subpath 1 grows with subpath 0",
        "source subpath 3 splits into target subpaths 11, 0 and 2",
        "source subpath 5 (an island in hole 4) shrinks away inside target subpath 2",
        "target subpaths 9 and 10 are born from source subpath 0 (the partner of their nearest neighbours)",
        "source subpaths 6 and 7 shrink away into their own centres",
    ]


def test_different_hosts_are_not_gathered():
    texts = ["source subpath 1 (a hole of subpath 0) shrinks away inside target subpath 0",
             "source subpath 2 (a hole of subpath 0) shrinks away inside target subpath 3"]
    assert summarised(texts) == texts


def test_holes_shrinking_away_make_one_clause(tmp_path):
    """Four holes without partner: one note clause, not four (a logo with 29 made 2,000 characters)."""
    holes = "".join(f"M{x} {y} h4 v4 h-4 Z" for x, y in ((5, 5), (20, 5), (5, 20), (20, 20)))
    src, tgt = tmp_path / "a.svg", tmp_path / "b.svg"
    src.write_text(HEAD + f'<path fill-rule="evenodd" d="M2 2 H38 V38 H2 Z {holes}"/></svg>')
    tgt.write_text(HEAD + '<path d="M2 2 H38 V38 H2 Z"/></svg>')
    result = CliRunner().invoke(main, ["check", str(src), str(tgt)])
    assert result.exit_code == 0, result.output
    assert (f"Note: {src}: source subpaths 1, 2, 3 and 4 (holes of subpath 0) shrink away inside target "
            f"subpath 0") in result.stderr.splitlines()
