"""What the bench's report scripts share: their arguments, CSV reading and number formatting."""
import csv
import json
import math
import pathlib
import statistics
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))  # report_sections


# Student's t, two-sided 95 %, by degrees of freedom (beyond 30: the normal's).
T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306,
        9: 2.262, 10: 2.228, 12: 2.179, 15: 2.131, 20: 2.086, 30: 2.042}


def t975(df):
    if df <= 0:
        return math.nan
    keys = sorted(k for k in T975 if k <= df)
    return T975[keys[-1]] if df <= 30 else 1.96


def arguments(argv):
    """The positional arguments and the --doc directory (default docs/validation)."""
    args, doc = list(argv), ROOT / "docs" / "validation"
    if "--doc" in args:
        at = args.index("--doc")
        doc = pathlib.Path(args[at + 1])
        del args[at:at + 2]
    return args, doc


def sweep_file_names(sweeps):
    """The sweep file each collected sweep directory was run from, by name, in backquotes."""
    index = [json.loads((pathlib.Path(s) / "sweep.json").read_text()) for s in sweeps]
    return [f"`{pathlib.Path(i.get('sweep_file', '')).name}`" for i in index]


def save_figure(fig, path, dpi=110):
    """Lays the figure out, writes it and frees it (matplotlib is imported by the caller)."""
    import matplotlib.pyplot as plt
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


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
    from report_sections import splice
    heading, name = section
    splice(ROOT / "docs" / "validation.md", pathlib.Path(doc_dir) / name, heading)
