"""What the bench's report scripts share: their arguments, CSV reading and number formatting."""
import csv
import math
import pathlib
import statistics

ROOT = pathlib.Path(__file__).resolve().parent.parent


def arguments(argv):
    """The positional arguments and the --doc directory (default docs/validation)."""
    args, doc = list(argv), ROOT / "docs" / "validation"
    if "--doc" in args:
        at = args.index("--doc")
        doc = pathlib.Path(args[at + 1])
        del args[at:at + 2]
    return args, doc


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(text):
    return float(text) if text not in ("", None) else None


def mean_se(values):
    """Mean and standard error of the values that are not None (se 0 for one, None for none)."""
    values = [v for v in values if v is not None]
    if not values:
        return None, None
    if len(values) == 1:
        return values[0], 0.0
    return statistics.mean(values), statistics.stdev(values) / math.sqrt(len(values))


def fmt(value, spec=".3g"):
    return "-" if value is None or (isinstance(value, float) and math.isnan(value)) else format(value, spec)


def write_csv(path, rows):
    """Rows of dicts, the union of their keys as columns, floats to 6 digits."""
    fields = list(dict.fromkeys(k for r in rows for k in r))
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        for r in rows:
            writer.writerow({k: ("" if r.get(k) is None else f"{r[k]:.6g}" if isinstance(r[k], float)
                                 else r[k]) for k in fields})


def splice_section(section, doc_dir):
    """Puts DOC_DIR's file of a report_sections section into docs/validation.md."""
    import sys
    sys.path.insert(0, str(ROOT / "scripts"))
    from report_sections import splice
    heading, name = section
    splice(ROOT / "docs" / "validation.md", pathlib.Path(doc_dir) / name, heading)
