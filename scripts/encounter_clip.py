"""An encounter as the ego vessel's camera sees it, as an animated GIF with the labels'
boxes drawn in: `aeolus.render` over a scenario, Pillow for the GIF.

    python scripts/encounter_clip.py assets/scenarios/camera_head_on.toml encounter.gif --frames 70
"""

import argparse

from PIL import Image, ImageDraw

import aeolus


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", help="a scenario TOML file, or `default` for the embedded one")
    parser.add_argument("out", nargs="?", default="encounter.gif")
    parser.add_argument("--frames", type=int, default=60, help="frames (default: 60)")
    parser.add_argument("--every", type=int, default=50, help="physics steps between frames (default: 50, 1 s)")
    parser.add_argument("--width", type=int, default=320)
    parser.add_argument("--height", type=int, default=240)
    parser.add_argument("--fov", type=float, default=50.0, help="horizontal field of view, degrees (default: 50)")
    parser.add_argument("--camera", default=None, help="a vessel's name or chase:NAME (default: the first vessel)")
    args = parser.parse_args()
    shots = aeolus.render(
        None if args.scenario == "default" else args.scenario, camera=args.camera, frames=args.frames, every=args.every, width=args.width, height=args.height,
        fov_deg=args.fov,
    )
    images = []
    for rgb, labels in shots:
        image = Image.fromarray(rgb)
        draw = ImageDraw.Draw(image)
        for label in labels:
            x, y, w, h = label["bbox"]
            draw.rectangle([x, y, x + w, y + h], outline=(255, 210, 0))
            draw.text((x, max(0, y - 11)), f"{label['name']} {label['distance_m']:.0f} m", fill=(255, 210, 0))
        images.append(image.convert("P", palette=Image.Palette.ADAPTIVE, colors=128))
    # Ten frames a second of the GIF: each is `every` physics steps of the scenario.
    images[0].save(args.out, save_all=True, append_images=images[1:], duration=100, loop=0, optimize=True)
    print(f"wrote {args.out}: {len(images)} frames")


if __name__ == "__main__":
    main()
