"""Look at the grasp world, headless: ``python -m orbcatch.grasping.play --object mug --hand barrett``.

Writes ``<out>.gif`` (the hand closing at a few poses over the object, the object moving as the physics
moves it) and ``<out>.png`` (a contact sheet of the grasps' last frames), and prints each grasp's contacts,
Ferrari-Canny epsilon, the slide's reward and what the object did.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from PIL import Image

from orbcatch.experiment.video import write_video
from orbcatch.grasping.display import closing_frames
from orbcatch.grasping.env import GraspEnv, grasp_reward
from orbcatch.grasping.hand import HANDS
from orbcatch.grasping.shapes import OBJECTS


def main(argv: list[str] | None = None) -> Path:
    parser = argparse.ArgumentParser(description="the grasp world, as a GIF and a PNG")
    parser.add_argument("--object", default="mug", choices=list(OBJECTS))
    parser.add_argument("--hand", default="barrett", choices=list(HANDS))
    parser.add_argument("--grasps", type=int, default=6, help="random poses to close the hand at")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--size", type=int, default=160, help="image size in pixels")
    parser.add_argument("--out", default="grasp_play", help="file stem of the .gif and .png")
    args = parser.parse_args(argv)
    if args.grasps < 1 or args.size < 32:
        parser.error(f"--grasps = {args.grasps}, --size = {args.size}: allowed --grasps >= 1, --size >= 32")

    env = GraspEnv(args.object, hand=args.hand, image_size=args.size, cache=False)
    rng = np.random.default_rng(args.seed)
    env.reset(seed=args.seed)
    poses = [(0, 0, 0, env.n_spread // 2)] + [
        (int(rng.integers(-1, 2)), int(rng.integers(-1, 2)), int(rng.integers(env.n_theta)), int(rng.integers(env.n_spread)))
        for _ in range(args.grasps - 1)]
    finals = []
    for pose in poses:
        env.pose[:] = pose
        result = env.execute()
        pose_obj, fingers = result.frames[-1] if result.frames else (env.object_pose, None)
        finals.append(env.render_frame(fingers, pose_obj))
        print(f"pose {pose}: {result.n_contacts} contacts, epsilon {result.quality:.3f}, reward {grasp_reward(result):g}, "
              f"object moved {result.shift:.2f} cm and turned {np.degrees(result.rotation):.1f} deg")
    out = Path(args.out)
    write_video(closing_frames(env, poses, every=6), out.with_suffix(".gif"), fps=12)
    Image.fromarray(np.concatenate(finals, axis=1)).save(out.with_suffix(".png"))
    print(f"wrote {out.with_suffix('.gif')} and {out.with_suffix('.png')}")
    return out


if __name__ == "__main__":
    main()
