#!/usr/bin/env bash
# scripts/check-links.sh: every relative link of README.md and docs/**/*.md points to a file or folder that exists,
# and a link's #anchor to a heading of the page it names (run by ctest). Web links are not followed; links inside
# code (fenced blocks, `spans`) are not links. Anchors are GitHub's: the heading lowercased, punctuation dropped,
# spaces as hyphens, a repeated heading's anchor suffixed -1, -2, ...; an <a id="..."> or name="..." counts too.
# Prints every broken link as FILE:LINE; exits 1 if there is one.
# Usage: scripts/check-links.sh [ROOT]   (ROOT: the source tree, default this one)
set -euo pipefail
cd "${1:-$(dirname "$0")/..}"
pages=()
[ -f README.md ] && pages+=(README.md)
if [ -d docs ]; then
  while IFS= read -r -d '' page; do pages+=("$page"); done < <(find docs -name '*.md' -type f -print0 | sort -z)
fi
python3 - "${pages[@]}" <<'PY'
import os, re, sys

def outside_fences(lines):
    """(line number, line) of the lines outside fenced code blocks."""
    fence = None
    for number, line in enumerate(lines, 1):
        marker = re.match(r"^\s*(```+|~~~+)", line)
        if marker:
            if fence is None:
                fence = marker.group(1)[0] * 3
            elif marker.group(1).startswith(fence):
                fence = None
            continue
        if fence is None:
            yield number, line

def prose(lines):
    """(line number, text) of the lines outside fenced code blocks, with inline code spans blanked."""
    for number, line in outside_fences(lines):
        yield number, re.sub(r"(`+)(.+?)\1", lambda m: " " * len(m.group(0)), line)

def anchors(path, cache={}):
    if path not in cache:
        found, seen = set(), {}
        lines = open(path, encoding="utf-8").read().splitlines()
        for _, text in prose(lines):
            found.update(re.findall(r"""<a\s+(?:id|name)=["']([^"']+)["']""", text))
        for _, text in prose_with_code(lines):
            heading = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", text)
            if not heading:
                continue
            title = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading.group(1))  # a link in a heading: its text
            slug = re.sub(r"[^\w\- ]", "", title.lower()).replace(" ", "-")
            count = seen.get(slug, 0)
            seen[slug] = count + 1
            found.add(slug if count == 0 else f"{slug}-{count}")
        cache[path] = found
    return cache[path]

def prose_with_code(lines):
    """As prose(), but with code spans kept (a heading's `code` is part of its anchor)."""
    for number, line in outside_fences(lines):
        yield number, line.replace("`", "")

broken, checked = 0, 0
link = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
definition = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+.*)?$")
for page in sys.argv[1:]:
    lines = open(page, encoding="utf-8").read().splitlines()
    for number, text in prose(lines):
        targets = [m.group(1) for m in link.finditer(text)]
        d = definition.match(text)
        if d:
            targets.append(d.group(1))
        for target in targets:
            if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.I):  # http:, https:, mailto:
                continue
            checked += 1
            path, _, anchor = target.partition("#")
            resolved = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
            problem = None
            if not os.path.exists(resolved):
                problem = f"no such file or folder: {resolved}"
            elif anchor and resolved.endswith(".md") and os.path.isfile(resolved) and anchor not in anchors(resolved):
                problem = f"no heading with anchor '#{anchor}' in {resolved}"
            if problem:
                broken += 1
                print(f"{page}:{number}: link '{target}': {problem}")
if broken:
    print(f"links: {broken} broken links in {len(sys.argv) - 1} pages")
    sys.exit(1)
print(f"links: ok ({checked} relative links in {len(sys.argv) - 1} pages)")
PY
