#!/usr/bin/python3
"""The trainer refuses to start on a bad parameter or a missing file, naming it, and exits 1."""
import os
import tempfile
import unittest

import rostest

import trainer_proc

HERE = os.path.dirname(os.path.abspath(__file__))
STARTED = "training episodes planned"


class TrainerBadParams(unittest.TestCase):
    def good(self, **changes):
        p = dict(task=trainer_proc.TASK, train_config=os.path.join(HERE, "trainer_tiny.yaml"),
                 results_dir=tempfile.mkdtemp(prefix="trainer_bad_"), demo="false")
        p.update(changes)
        return {k: v for k, v in p.items() if v is not None}

    def assert_refused(self, needles, **changes):
        rc, out = trainer_proc.run(30, **self.good(**changes))
        self.assertEqual(rc, 1, out)
        for n in needles:
            self.assertIn(n, out)
        self.assertNotIn(STARTED, out, "it started")

    def test_unknown_backend(self):
        self.assert_refused(["backend", "foo"], backend="foo")

    def test_unknown_energy_source(self):
        self.assert_refused(["energy_source", "joules", "measured", "efforts", "power"], energy_source="joules")

    def test_power_timeout_not_positive(self):
        self.assert_refused(["power_timeout"], energy_source="power", power_timeout="0.0")

    def test_missing_results_dir(self):
        self.assert_refused(["results_dir", "required"], results_dir=None)

    def test_missing_task_file(self):
        self.assert_refused(["task", "/no/such/task.yaml"], task="/no/such/task.yaml")

    def test_missing_task(self):
        self.assert_refused(["task", "required"], task=None)

    def test_bad_init(self):
        self.assert_refused(["init", "/no/such/gait.yaml"], init="/no/such/gait.yaml")

    def test_refused_randomisation_with_the_graph_backend(self):
        # The graph backend randomises too: a refused range is refused before anything runs.
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
            f.write("kp_scale: [-1.0, 1.0]\n")
        self.assert_refused(["randomisation", f.name, "kp_scale"], backend="graph", randomisation=f.name)

    def test_randomisation_of_a_real_fish(self):
        self.assert_refused(["randomisation", "real fish"], backend="graph", real_fish="true",
                            randomisation=os.path.join(HERE, "..", "..", "config", "randomisation.yaml"))

    def test_bad_randomisation_file(self):
        self.assert_refused(["randomisation", "/no/such/randomisation.yaml"],
                            randomisation="/no/such/randomisation.yaml")

    def test_a_task_whose_train_config_is_missing(self):
        # ~train_config unset: the task's train_config is the default, and a task naming a file
        # that is not there is refused naming the task and its key.
        with open(trainer_proc.TASK) as f:
            task = f.read()
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
            f.write(task + "train_config: no_such_train_config.yaml\n")
        self.assert_refused(["task", f.name, "key 'train_config' = 'no_such_train_config.yaml': no such file"],
                            task=f.name, train_config=None)

    def test_the_task_names_the_default_train_config(self):
        # ~train_config unset: config/task1.yaml's train_config (train_track_prior.yaml: 834 training
        # episodes, 7 phases), with the graph backend too; it then waits for the graph, which is not up.
        task1 = os.path.join(HERE, "..", "..", "config", "task1.yaml")
        rc, out = trainer_proc.run(30, **self.good(task=task1, train_config=None, backend="graph", service_wait="1.0"))
        self.assertEqual(rc, 1, out)
        self.assertIn("backend graph, task task1, 7 phases, 834 training episodes planned", out)

    def test_a_real_fish_trains_the_shipped_config_in_its_one_world(self):
        # config/task1.yaml's train_config randomises its compensator episodes and verifies each
        # phase in 8 drawn worlds. A real fish has its own world only: the trainer says so and trains
        # the same 834 episodes in it (it had refused the shipped config). It then waits for the graph.
        task1 = os.path.join(HERE, "..", "..", "config", "task1.yaml")
        rc, out = trainer_proc.run(30, **self.good(task=task1, train_config=None, backend="graph", real_fish="true",
                                                   service_wait="1.0"))
        self.assertEqual(rc, 1, out)
        self.assertIn("a real fish swims in its one world", out)
        self.assertIn("randomisation_compensator.yaml, verify_worlds 8", out)
        self.assertIn("backend graph, task task1, 7 phases, 834 training episodes planned", out)

    def test_a_tank_that_does_not_hold_the_task(self):
        # The target (0.5, 0) is 0.1 m from x_max: not inside with the 0.2 m margin. Both are named.
        self.assert_refused(["tank", "-1 0.6 -1 1", "trainer_test", "target 1 (0.5, 0)", "0.2 m"],
                            backend="graph", tank="-1 0.6 -1 1")

    def test_a_tank_that_is_not_a_rectangle(self):
        self.assert_refused(["tank", "1 2 3", "x_min x_max y_min y_max"], backend="graph", tank="1 2 3")
        self.assert_refused(["tank", "x_min < x_max"], backend="graph", tank="2 1 -1 1")

    def test_an_unknown_reset(self):
        self.assert_refused(["reset", "teleport", "swim_back", "operator"], backend="graph", real_fish="true",
                            reset="teleport")

    def test_swim_back_in_simulation(self):
        self.assert_refused(["reset", "swim_back", "real_fish"], backend="graph", reset="swim_back")

    def test_swim_back_failures_out_of_range(self):
        self.assert_refused(["swim_back_failures", "0"], backend="graph", real_fish="true", reset="swim_back",
                            swim_back_failures="0")

    def test_a_missing_swim_back_gait(self):
        self.assert_refused(["swim_back_gait", "/tmp/asc_fish_no_such_gait.yaml", "best"], backend="graph",
                            real_fish="true", reset="swim_back", swim_back_gait="/tmp/asc_fish_no_such_gait.yaml")

    def test_a_negative_wall_margin(self):
        self.assert_refused(["wall_margin", "-0.1"], backend="graph", tank="-1 2 -1 1", wall_margin="-0.1")

    def test_a_tank_in_process(self):
        self.assert_refused(["tank", "backend graph"], tank="-1 2 -1 1")

    def test_service_wait_out_of_range(self):
        self.assert_refused(["service_wait", "0"], service_wait="0.0")

    def test_a_graph_without_its_nodes_is_named_after_the_service_wait(self):
        # The graph backend waits ~service_wait for a node that is not up yet, then names what is missing.
        rc, out = trainer_proc.run(30, **self.good(backend="graph", service_wait="1.0"))
        self.assertEqual(rc, 1, out)
        # The first service the run needs is sac_compensator's (es0 runs with the compensator off).
        self.assertIn("waiting up to 1 s (~service_wait) for sac_compensator/set_learning", out)
        self.assertIn("service sac_compensator/set_learning is not available after 1", out)

    def test_a_double_where_an_integer_is_expected(self):
        # roscpp would round seed 1.5 to 2: a different run than the one asked for.
        self.assert_refused(["seed = 1.5 is a double where an integer is expected"], seed="1.5")
        self.assert_refused(["threads = 2.0 is a double"], threads="2.0")

    def test_threads_out_of_range(self):
        self.assert_refused(["threads", "0"], threads=0)

    def test_two_bad_parameters_are_both_named(self):
        # One refusal names every bad parameter, not only the first one read.
        self.assert_refused(["2 bad parameters", "threads = 0", "backend = 'foo'"], threads=0, backend="foo")

    def test_wrong_type(self):
        self.assert_refused(["demo", "wrong type"], demo="maybe")

    def test_bad_train_config(self):
        self.assert_refused(["train_config", trainer_proc.TASK], train_config=trainer_proc.TASK)

    def test_another_runs_checkpoint(self):
        d = tempfile.mkdtemp(prefix="trainer_bad_ckpt_")
        os.makedirs(os.path.join(d, "checkpoint"))
        with open(os.path.join(d, "checkpoint", "state.yaml"), "w") as f:
            f.write("format: 4\nrun: {backend: inproc, task: {name: another}}\ncompleted_phases: 1\n")
        self.assert_refused(["results_dir", "another run", "config.mode is missing there"], results_dir=d)


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "trainer_bad_params", TrainerBadParams)
