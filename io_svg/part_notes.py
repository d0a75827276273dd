"""The matching's notes on one file, told once per kind: many parts alike in one clause.

:mod:`io_svg.pairing` says what happens to each part without partner, one clause each
("source subpath 1 (a hole of subpath 0) shrinks away inside target subpath 0"). A logo
with 29 holes that all shrink away inside the same part made a note line of 2,000
characters saying so 29 times. :func:`summarised` gathers the clauses that differ only
in the part they are about into one ("source subpaths 1, 2 and 3 (holes of subpath 0)
shrink away inside target subpath 0"), in the order their first clause came; a clause
with nothing alike is kept as it is.
"""

from __future__ import annotations

import re

__all__ = ["summarised"]

_N = r"(\d+)"
#: (pattern, plural form): the pattern's group "k" is the part the clause is about; the
#: plural form takes {ks} (the parts, listed; a merge's or split's matched part "mate"
#: first) and the pattern's other named groups.
_KINDS = [
    (re.compile(r"^source subpaths (?P<mate>\d+) and (?P<k>\d+) merge into target subpath (?P<best>\d+)$"),
     "source subpaths {ks} merge into target subpath {best}"),
    (re.compile(r"^source subpath (?P<best>\d+) splits into target subpaths (?P<mate>\d+) and (?P<k>\d+)$"),
     "source subpath {best} splits into target subpaths {ks}"),
    (re.compile(rf"^(?P<side>source|target) subpath (?P<k>\d+) \(a hole of subpath (?P<m>\d+)\) "
                rf"(?P<verb>shrinks away|is born) inside (?P<where>(?:source|target) subpath {_N})$"),
     "{side} subpaths {ks} (holes of subpath {m}) {verb} inside {where}"),
    (re.compile(rf"^(?P<side>source|target) subpath (?P<k>\d+) \(an island in hole (?P<m>\d+)\) "
                rf"(?P<verb>shrinks away|is born) inside (?P<where>(?:source|target) subpath {_N})$"),
     "{side} subpaths {ks} (islands in hole {m}) {verb} inside {where}"),
    (re.compile(r"^(?P<side>source|target) subpath (?P<k>\d+) (?P<verb>shrinks away with|grows with) "
                r"subpath (?P<m>\d+)$"),
     "{side} subpaths {ks} {verb} subpath {m}"),
    (re.compile(r"^(?P<side>source|target) subpath (?P<k>\d+) (?P<verb>shrinks away into|is born from) "
                r"(?P<host>(?:source|target) subpath \d+) \(the partner of its nearest neighbour\)$"),
     "{side} subpaths {ks} {verb} {host} (the partner of their nearest neighbours)"),
    (re.compile(r"^(?P<side>source|target) subpath (?P<k>\d+) (?P<verb>shrinks away into|is born from) "
                r"its own centre$"),
     "{side} subpaths {ks} {verb} their own centres"),
]
#: Verbs as they read after a plural subject.
_PLURAL = {"shrinks away": "shrink away", "is born": "are born", "shrinks away with": "shrink away with",
           "grows with": "grow with", "shrinks away into": "shrink away into", "is born from": "are born from"}


def _listed(ks: list[str]) -> str:
    return ks[0] if len(ks) == 1 else ", ".join(ks[:-1]) + " and " + ks[-1]


def summarised(texts: list[str]) -> list[str]:
    """``texts`` with the clauses alike gathered, each group where its first clause was.

    >>> summarised(["source subpath 1 shrinks away with subpath 0", "target subpath 4 grows with subpath 2",
    ...             "source subpath 3 shrinks away with subpath 0"])
    ['source subpaths 1 and 3 shrink away with subpath 0', 'target subpath 4 grows with subpath 2']
    """
    groups: dict[tuple, list] = {}
    order: list = []
    for text in texts:
        for i, (pattern, plural) in enumerate(_KINDS):
            m = pattern.match(text)
            if m:
                fields = {k: v for k, v in m.groupdict().items() if k != "k"}
                key = (i, tuple(sorted(fields.items())))
                if key not in groups:
                    groups[key] = [plural, fields, []]
                    order.append(key)
                groups[key][2].append((m.group("k"), text))
                break
        else:
            order.append(text)
    out = []
    for key in order:
        if isinstance(key, str):
            out.append(key)
            continue
        plural, fields, items = groups[key]
        if len(items) == 1:
            out.append(items[0][1])
            continue
        fields = {k: _PLURAL.get(v, v) if k == "verb" else v for k, v in fields.items()}
        ks = [k for k, _ in items]
        if "mate" in fields:  # merges and splits name the matched part first: "subpaths 13, 0, 1 and 2"
            ks = [fields.pop("mate")] + ks
        out.append(plural.format(ks=_listed(ks), **fields))
    return out
