#!/usr/bin/python3
"""fish_markers must refuse to start on a bad parameter, naming it and the value."""

import rostest

import trainer_proc


class FishMarkersBadParams(trainer_proc.NodeRefusals):
    NODE = "fish_markers"

    def test_negative_rate(self):
        self.assert_refused("rate", "rate:=-1.0")

    def test_zero_reach_radius(self):
        self.assert_refused("reach_radius", "reach_radius:=0.0")

    def test_wrong_number_of_link_lengths(self):
        self.assert_refused("link_lengths", "link_lengths:=[0.3, 0.1]")

    def test_a_double_where_an_integer_is_expected(self):
        self.assert_refused("trail_length = 10.5 is a double where an integer is expected", "trail_length:=10.5")

    def test_negative_link_length(self):
        self.assert_refused("link_lengths", "link_lengths:=[0.291, -0.062, 0.062, 0.062, 0.137]")


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "fish_markers_bad_params", FishMarkersBadParams)
