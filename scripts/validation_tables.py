#!/usr/bin/env python3
"""Rewrites docs/VALIDATION.md between its 'validate:begin' and 'validate:end' markers with the tables
of the validation.json files of `make validate` (scripts/validate.sh)."""
import json
import pathlib
import sys

doc, outdir, cases = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), sys.argv[3:]
lines = ["<!-- validate:begin (written by make validate; do not edit by hand) -->", ""]
for case in cases:
    v = json.loads((outdir / case / "validation.json").read_text())
    s = v["settings"]
    lines += [f"### {case}", "",
              f"`{pathlib.Path(s['motion']).name}`, static frames {s['static_frames']} of "
              f"`{pathlib.Path(s['static']).name}`, marker set `{pathlib.Path(s['markers']).stem}`, held out "
              f"{', '.join(h.split(':')[-1] for h in s['hold_out'])}; {v['solve']['converged']} of "
              f"{v['solve']['frames']} frames converged, tracked markers {v['solve']['tracked_marker_rms_mm']:.1f} mm "
              f"RMS; static marker RMS {v['calibration']['static_marker_rms_before_mm']:.1f} mm before calibration, "
              f"{v['calibration']['static_marker_rms_after_mm']:.1f} mm after.", "",
              "| held out | Site | RMS (mm) | median | max | frames | rigid floor (mm RMS) |",
              "|---|---|---|---|---|---|---|"]
    for name, h in v["held_out"].items():
        floor = f"{h['rigid_floor']['rms_mm']:.1f}" if "rigid_floor" in h else "–"
        lines.append(f"| {name.split(':')[-1]} | {h['site']} | {h['rms_mm']:.1f} | {h['median_mm']:.1f} | "
                     f"{h['max_mm']:.1f} | {h['frames']} | {floor} |")
    lines.append("")
    if "scapula_deg" in v:
        lines += ["| scapula, solved − measured (deg) | RMS | mean | max |", "|---|---|---|---|"]
        for k in ("internal_rotation", "upward_rotation", "posterior_tilt"):
            a = v["scapula_deg"][k]
            lines.append(f"| {k.replace('_', ' ')} | {a['rms']:.1f} | {a['mean']:+.1f} | {a['max']:.1f} |")
        lines.append("")
    names = [n.split(":")[-1] for n in v["held_out"]]
    floors = any("rigid_floor" in h for h in v["held_out"].values())
    head = "| elevation | frames | " + " | ".join(f"{n} (mm)" for n in names)
    sep = "|---|---|" + "---|" * len(names)
    if "scapula_deg" in v:
        head += " | IR | UR | PT (deg RMS)"
        sep += "---|---|---|"
    lines += [head + " |", sep]
    for b in v["elevation_bins"]:
        row = f"| {b['elevation_from_deg']:.0f}–{b['elevation_to_deg']:.0f}° | {b['frames']} | "
        row += " | ".join((f"{h['rms_mm']:.1f}" + (f" ({h['rigid_floor']['rms_mm']:.1f})" if "rigid_floor" in h else ""))
                          if h["frames"] else "–" for h in b["held_out"].values())
        if "scapula_deg" in b:
            row += " | " + " | ".join(f"{b['scapula_deg'][k]['rms']:.1f}" if b["scapula_deg"][k]["frames"] else "–"
                                      for k in ("internal_rotation", "upward_rotation", "posterior_tilt"))
        lines.append(row + " |")
    if floors:
        lines += ["", "(in brackets: the rigid floor of the bin)"]
    lines.append("")
lines.append("<!-- validate:end -->")
text = doc.read_text()
a, b = text.find("<!-- validate:begin"), text.find("<!-- validate:end -->")
if a < 0 or b < 0:
    sys.exit(f"{doc}: no validate:begin / validate:end markers")
doc.write_text(text[:a] + "\n".join(lines) + text[b + len("<!-- validate:end -->"):])
