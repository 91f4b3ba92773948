"""docparts: the pieces of a generated page's prose that its generator repeats or chooses between.

A page's template (tools/templates/PAGE.md, filled with docstamp.fill) holds the prose that appears once.
What a generator writes once per item (a campaign, a fault type, a figure) or picks among by the
numbers (a claim that holds or does not) lives beside it in tools/templates/PAGE.parts.md, as named
parts:

    <!-- part: NAME -->
    text with $placeholders (string.Template, as in the page's template; $$ for a dollar sign)

A part runs from its marker line to the next line that begins with "<!--": the next part's marker, or
a comment (which may span lines up to its "-->") that heads a group of parts. Text before the first
marker or comment is a note to whoever edits the file; any other text outside a part is an error. A
part's trailing newlines are dropped, so that parts may be set apart by blank lines; everything else is
kept as written, leading spaces included (a list item's continuation line starts with two). Use from a
generator:

    import docparts
    part = docparts.Parts(os.path.join(REPO, "tools/templates/PAGE.parts.md"))
    line = part("claim_holds", runs=12)      # KeyError naming the part for an unknown part or key
"""

import os
import re

import docstamp

MARKER_RE = re.compile(r"<!-- part: ([A-Za-z0-9_.-]+) -->$")


def read(path):
    """{name: text} of the parts file at path; a name given twice, or text outside a part, is an error."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    parts = {}
    name, body, seen_marker, in_comment = None, [], False, False

    def close():
        if name is not None:
            parts[name] = "\n".join(body).rstrip("\n")

    for number, line in enumerate(lines, 1):
        if in_comment:
            in_comment = "-->" not in line
            continue
        if line.startswith("<!--"):
            close()
            seen_marker = True
            m = MARKER_RE.match(line)
            if m:
                name, body = m.group(1), []
                if name in parts:
                    raise ValueError("%s:%d: part '%s' is given twice" % (path, number, name))
            else:
                name, in_comment = None, "-->" not in line
        elif name is not None:
            body.append(line)
        elif seen_marker and line.strip():
            raise ValueError("%s:%d: text outside a part: %s" % (path, number, line))
    close()
    return parts


class Parts:
    """The parts of one file, filled by name: parts("name", key=value, ...)."""

    def __init__(self, path):
        self.path = path
        self.text = read(path)

    def __call__(self, name, /, **values):
        if name not in self.text:
            raise KeyError("%s has no part '%s'" % (os.path.relpath(self.path), name))
        try:
            return docstamp.fill(self.text[name], **values)
        except KeyError as e:
            raise KeyError("part '%s' of %s: %s" % (name, os.path.relpath(self.path), e.args[0]))
