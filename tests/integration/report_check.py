"""Checks a page of scripts/report.py: it parses as HTML (every element
closed in order), every expected figure is present as an inline <svg> or
explicitly skipped, and nothing points outside the page (every href/src is
a #fragment or a data: URI; no url(http...), no <script>, no <link>).

usage: report_check.py PAGE.html FIG_ID=drawn|skipped ...   (exit 0 good, 1 with one line per problem)
"""
import re
import sys
from html.parser import HTMLParser

VOID = {"meta", "br", "img", "input", "hr", "link", "col", "area", "base", "embed", "source", "wbr"}


class Page(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.problems, self.ids, self.svg_in_figure, self.skips = [], [], set(), 0, 0
        self.last_h3 = None
        self.drawn, self.skipped = set(), set()
        self.in_skip = False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for k in ("href", "src", "xlink:href"):
            v = a.get(k)
            if v is not None and not (v.startswith("#") or v.startswith("data:")):
                self.problems.append(f"<{tag} {k}={v[:60]!r}>: points outside the page")
        if tag in ("script", "link", "iframe", "object"):
            self.problems.append(f"<{tag}> element: the page must stand alone")
        if tag == "h3" and "id" in a:
            self.last_h3 = a["id"]
        if tag == "svg" and self.stack and self.stack[-1] == "figure" and self.last_h3:
            self.drawn.add(self.last_h3)
        if tag == "p" and a.get("class") == "skipped" and self.last_h3:
            self.skipped.add(self.last_h3)
        if tag not in VOID and not tag.endswith("/"):
            self.stack.append(tag)

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in VOID and self.stack and self.stack[-1] == tag:
            self.stack.pop()

    def handle_endtag(self, tag):
        if tag in VOID:
            return
        if not self.stack or self.stack[-1] != tag:
            self.problems.append(f"</{tag}> closes <{self.stack[-1] if self.stack else 'nothing'}>")
            return
        self.stack.pop()


def main():
    text = open(sys.argv[1], encoding="utf-8").read()
    p = Page()
    p.feed(text)
    p.close()
    if p.stack:
        p.problems.append(f"unclosed elements at the end: {p.stack}")
    if re.search(r"url\(\s*['\"]?https?:", text):
        p.problems.append("a CSS url() points to the network")
    if not text.startswith("<!DOCTYPE html>"):
        p.problems.append("no <!DOCTYPE html> first")
    for want in sys.argv[2:]:
        fig, state = want.split("=")
        got = "drawn" if fig in p.drawn else "skipped" if fig in p.skipped else "absent"
        if got != state:
            p.problems.append(f"figure {fig}: expected {state}, found {got}")
    for line in p.problems:
        print(line)
    return 1 if p.problems else 0


if __name__ == "__main__":
    sys.exit(main())
