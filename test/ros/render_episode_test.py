#!/usr/bin/python3
"""render_episode writes frames of the asked size that show the fish (and the target) on the water."""
import math
import os
import shutil
import subprocess
import tempfile
import unittest

import matplotlib.image as mpimg
import numpy as np
import rostest

from trainer_proc import find_node  # the executables of this package (devel/lib/asc_fish)

COLUMNS = "t,x,y,yaw,q1,q2,q3,q4,dq1,dq2,dq3,dq4,tau1,tau2,tau3,tau4,energy,cmd1,cmd2,cmd3,cmd4"
W, H = 320, 200


def write_trajectory(path, duration=2.0, dt=0.02, bend=0.6):
    with open(path, "w") as f:
        f.write(COLUMNS + "\n")
        for k in range(int(round(duration / dt)) + 1):
            t = k * dt
            # The body bends from straight (t = 0) to a C shape (t = duration).
            q = [bend * t / duration] * 4
            row = [t, 0.1 * t, 0.0, 0.0] + q + [0.0] * 8 + [0.0] + q
            f.write(",".join(repr(float(v)) for v in row) + "\n")


def fish_mask(img):
    # The fish is orange-brown, the floor and water blue-grey: red well above blue.
    return img[..., 0] > img[..., 2] + 0.1


def red_mask(img):
    return (img[..., 0] > 0.25) & (img[..., 1] < 0.1) & (img[..., 2] < 0.1)


class RenderEpisode(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="render_episode_")
        self.traj = os.path.join(self.dir, "trajectory.csv")
        write_trajectory(self.traj)

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def render(self, *args):
        out = os.path.join(self.dir, "out")
        p = subprocess.run([find_node("render_episode"), "--trajectory", self.traj, "--out", out,
                            "--width", str(W), "--height", str(H)] + list(args),
                           capture_output=True, text=True, timeout=180)
        return p.returncode, p.stdout + p.stderr, out

    def test_frames_have_the_size_and_show_the_fish(self):
        rc, text, out = self.render("--fps", "5", "--strip", "3")
        self.assertEqual(rc, 0, text)
        frames = sorted(f for f in os.listdir(out) if f.startswith("frame_"))
        self.assertEqual(len(frames), 11, frames)  # 2 s at 5 fps, both ends included
        first = mpimg.imread(os.path.join(out, frames[0]))
        last = mpimg.imread(os.path.join(out, frames[-1]))
        for img in (first, last):
            self.assertEqual(img.shape[:2], (H, W))
            self.assertGreater(float(np.var(img[..., :3])), 1e-4)
            fish = fish_mask(img)
            # The camera follows the fish: it is in the middle, and not in the corners (the water).
            self.assertGreater(int(fish[H // 4:3 * H // 4, W // 4:3 * W // 4].sum()), 200)
            for corner in (fish[:20, :20], fish[-20:, -20:], fish[-20:, :20]):
                self.assertEqual(int(corner.sum()), 0)
            background = img[-20:, -20:, :3].reshape(-1, 3).mean(axis=0)
            body = img[..., :3][fish].mean(axis=0)
            self.assertGreater(float(np.abs(body - background).max()), 0.2)
        # The body bent between the first and the last frame, so the images differ where the fish is.
        self.assertGreater(int((fish_mask(first) != fish_mask(last)).sum()), 100)
        strip = mpimg.imread(os.path.join(out, "filmstrip.png"))
        self.assertEqual(strip.shape[:2], (H, 3 * W))
        for n in range(3):
            self.assertGreater(int(fish_mask(strip[:, n * W:(n + 1) * W]).sum()), 200)

    def test_target_is_drawn(self):
        rc, text, out = self.render("--fps", "1", "--strip", "0")
        self.assertEqual(rc, 0, text)
        plain = mpimg.imread(os.path.join(out, "frame_00000.png"))
        shutil.rmtree(out)
        rc, text, out = self.render("--fps", "1", "--strip", "0", "--target", "0.15,0.1")
        self.assertEqual(rc, 0, text)
        marked = mpimg.imread(os.path.join(out, "frame_00000.png"))
        self.assertEqual(int(red_mask(plain).sum()), 0)
        self.assertGreater(int(red_mask(marked).sum()), 50)

    def test_bad_trajectory_is_refused_naming_the_line(self):
        with open(self.traj) as f:
            lines = f.readlines()
        lines[3] = lines[3].replace(lines[3].split(",")[1], "nan", 1)
        with open(self.traj, "w") as f:
            f.writelines(lines)
        rc, text, _ = self.render()
        self.assertEqual(rc, 2, text)
        self.assertIn("trajectory.csv:4", text)

    def test_bad_arguments_are_refused(self):
        rc, text, _ = self.render("--width", "-5")
        self.assertEqual(rc, 2, text)
        self.assertIn("--width", text)
        rc, text, _ = self.render("--view", "sideways")
        self.assertEqual(rc, 2, text)
        self.assertIn("sideways", text)
        rc, text, _ = self.render("--model", os.path.join(self.dir, "none.xml"))
        self.assertEqual(rc, 2, text)
        self.assertIn("none.xml", text)


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "render_episode", RenderEpisode)
