"""docs/validation.md's sections that come from their own studies: section 6,
the paper's relaxation procedure (bench/paper_profile_report.py writes
docs/validation/paper_profile.md), and section 7, the scale study
(bench/scale_study_report.py writes docs/validation/scale_study.md), and
section 8, water (bench/water_report.py writes docs/validation/water_claims.md). Those
scripts and scripts/validation_report.py all put them there, so none drops
another's part."""
import pathlib

PAPER_PROFILE = ("## 6. The stress exponent: the paper's relaxation procedure and the other hypotheses", "paper_profile.md")
SCALE_STUDY = ("## 7. The scale study (Table 2, Eq. 16, Figs. 21-24)", "scale_study.md")
WATER = ("## 8. Water: Oldecop and Alonso's findings as claims", "water_claims.md")
SECTIONS = (PAPER_PROFILE, SCALE_STUDY, WATER)


def splice(validation_md, section_md, heading):
    """Puts section_md (without its title, its headings one level down, its
    links relative to docs/) into validation_md under heading: in place of
    that section if it is there, else at the end."""
    validation_md, section_md = pathlib.Path(validation_md), pathlib.Path(section_md)
    if not section_md.exists() or not validation_md.exists():
        return
    body = section_md.read_text().split("\n", 1)[1]
    body = body.replace("\n## ", "\n### ").replace("](" + section_md.stem, "](validation/" + section_md.stem)
    body = body.replace("](../", "](")
    section = heading + "\n\n" + body.strip() + "\n"
    text = validation_md.read_text()
    if heading in text:
        start = text.index(heading)
        end = text.find("\n## ", start + len(heading))
        rest = "" if end < 0 else "\n" + text[end + 1:]
        text = text[:start] + section + rest
    else:
        text = text.rstrip() + "\n\n" + section
    validation_md.write_text(text)


def splice_all(docs_dir):
    docs_dir = pathlib.Path(docs_dir)
    for heading, name in SECTIONS:
        splice(docs_dir / "validation.md", docs_dir / "validation" / name, heading)
