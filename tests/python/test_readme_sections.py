"""Every README section cited by heading in code and docs exists.

Code and docs point to documentation as `sim_host/README.md, "Speed"` or
`README ("Resumable")`; a heading that is renamed or moved leaves such a
pointer dangling with nothing to notice.  The cited text must be a heading
of that README, or the bold lead of a paragraph ("**Profile.** ..."); a
trailing parenthesis may be left out, and a heading "A: B" may be cited as
A or as B."""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

from helpers import ROOT

# path, then commas, spaces, brackets or a comment's leader, then "Title"
# (a path may break after a slash: "controller_fmu/\n * README.md")
CITE = re.compile(r'(?P<path>(?:[\w.-]+/(?:\n[ \t]*(?:\*|#|//)?[ \t]*)?)*README(?:\.md)?)`?[ \t\n,(*#/]{1,12}(?:section\s+)?"(?P<title>[^"\n]+(?:\n[^"\n]+)?)"')
SKIP = ("results/", "tests/fmi_headers/")


def headings(readme: Path) -> set[str]:
    out, fenced = set(), False
    for line in readme.read_text().splitlines():
        if line.startswith("```"):
            fenced = not fenced
        elif not fenced and (m := re.match(r"#{1,6}\s+(.*\S)", line)):
            h = m.group(1)
            # "Physics profiles (`physics/profiles.yaml`)" is cited as "Physics
            # profiles", "The default: USSR as it ran" as either half
            out |= {h, re.sub(r"\s*\(.*\)$", "", h), *(x.strip() for x in h.split(": ", 1))}
        elif not fenced and (m := re.match(r"\*\*([^*]+?)\.\*\*", line)):
            # a run-in heading: "**Profile.** Fig. 3's experiments use ..."
            out |= {m.group(1), re.sub(r"\s*\(.*\)$", "", m.group(1))}
    return out


def citations():
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    for name in files:
        if name.startswith(SKIP) or name == Path(__file__).relative_to(ROOT).as_posix():
            continue
        try:
            text = (ROOT / name).read_text()
        except (UnicodeDecodeError, IsADirectoryError, FileNotFoundError):
            continue
        for m in CITE.finditer(text):
            path = re.sub(r"\s|\*|#|//", "", m.group("path").replace("/\n", "/"))
            readme = ROOT / (path if path.endswith(".md") else path + ".md")
            # a title broken over two comment lines
            title = re.sub(r"\s*\n\s*(?:[*#]|//)?\s*", " ", m.group("title")).strip()
            line = text.count("\n", 0, m.start()) + 1
            yield name, line, readme, title


def test_there_are_citations_to_check():
    assert sum(1 for _ in citations()) >= 30


def test_every_cited_readme_section_exists():
    cache: dict[Path, set[str]] = {}
    broken = []
    for name, line, readme, title in citations():
        if not readme.is_file():
            broken.append(f"{name}:{line}: {readme.relative_to(ROOT)} does not exist")
            continue
        if title not in cache.setdefault(readme, headings(readme)):
            broken.append(f'{name}:{line}: {readme.relative_to(ROOT)} has no section "{title}"')
    assert not broken, "\n".join(broken)
