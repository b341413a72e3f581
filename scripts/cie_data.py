#!/usr/bin/env python3
"""Writes data/cie/: the CIE 1931 2 degree observer and the named illuminants that
lumina's spectral mode reads, from the colour-science package, which redistributes the
CIE's tables.

    python3 -m venv /tmp/cs && /tmp/cs/bin/pip install colour-science==0.4.6
    /tmp/cs/bin/python scripts/cie_data.py

Each file: comment lines (#) with the source and the licence, then `wavelength_nm,...`
and one row per wavelength, values as colour-science gives them (Python's repr).
"""
import pathlib
import warnings

warnings.filterwarnings("ignore")
import colour  # noqa: E402

OUT = pathlib.Path(__file__).resolve().parent.parent / "data" / "cie"
LICENCE = (
    "# Source: CIE, via the colour-science package {version} (colour.{table}).\n"
    "# Licence: the CIE's datasets are published under CC BY-SA 4.0 (CIE, https://cie.co.at/data-tables);\n"
    "# this file is that data, unchanged, and shares its licence. Written by scripts/cie_data.py.\n"
)


def write(name, table, header, rows):
    text = LICENCE.format(version=colour.__version__, table=table) + header + "\n"
    text += "".join(",".join(repr(float(v)) for v in row) + "\n" for row in rows)
    (OUT / name).write_text(text)


OUT.mkdir(parents=True, exist_ok=True)
cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
write("cie1931_2deg.csv", 'MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]', "wavelength_nm,x_bar,y_bar,z_bar",
      [(w, *cmfs[w]) for w in cmfs.wavelengths])
for name, key in [("D65", "D65"), ("D50", "D50"), ("A", "A"), ("E", "E"), ("F2", "FL2"), ("F7", "FL7"),
                  ("F11", "FL11")]:
    sd = colour.SDS_ILLUMINANTS[key]
    write(f"illuminant_{name}.csv", f'SDS_ILLUMINANTS["{key}"]', "wavelength_nm,value",
          [(w, sd[w]) for w in sd.wavelengths])
print(f"wrote {len(list(OUT.glob('*.csv')))} files to {OUT}")
