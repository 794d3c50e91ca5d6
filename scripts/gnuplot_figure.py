"""One gnuplot figure written twice: a PNG (pngcairo) and an SVG beside it, same size, same body.

    write_png_and_svg("plots/x.png", 1280, 480, ["plot sin(x)"])  ->  plots/x.png, plots/x.svg

Text is drawn as written (noenhanced: underscores stay underscores), in DejaVu Sans; the SVG gets a
white background like the PNG.
"""

import os
import subprocess


def write_png_and_svg(path, width, height, body, font_size=10):
    """Runs gnuplot on `body` (a list of commands) once per format; `path` names the PNG."""
    for ext, term in (("png", "pngcairo"), ("svg", "svg")):
        out = os.path.splitext(path)[0] + "." + ext
        extra = " background '#ffffff'" if ext == "svg" else ""
        head = [f"set terminal {term} size {width},{height} noenhanced font 'DejaVu Sans,{font_size}'{extra}",
                f"set output '{out}'"]
        subprocess.run(["gnuplot"], input="\n".join(head + list(body) + ["unset output"]) + "\n", text=True, check=True)
