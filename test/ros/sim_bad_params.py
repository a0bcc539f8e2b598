#!/usr/bin/python3
"""mujoco_fish_sim must refuse to start on a bad parameter or a missing model, naming it."""

import rostest

import trainer_proc


class SimBadParams(trainer_proc.NodeRefusals):
    NODE = "mujoco_fish_sim"

    def test_negative_control_period(self):
        self.assert_refused("control_period", "control_period:=-0.02")

    def test_unknown_mode(self):
        self.assert_refused("mode", "mode:=turbo")

    def test_lockstep_without_sim_time(self):
        self.assert_refused("use_sim_time", "mode:=lockstep")

    def test_period_not_a_multiple_of_timestep(self):
        self.assert_refused("whole multiple", "control_period:=0.021")

    def test_negative_power_meter_rate(self):
        self.assert_refused("power_meter_rate", "power_meter_rate:=-1")

    def test_power_meter_rate_off_the_ticks_in_lockstep(self):
        # (Refused for the missing /use_sim_time too: every bad parameter is named.)
        self.assert_refused("whole multiple of the control rate", "mode:=lockstep", "power_meter_rate:=30")

    def test_rail_voltage_not_positive(self):
        self.assert_refused("rail_voltage", "power_meter_rate:=100", "rail_voltage:=0")

    def test_missing_model(self):
        self.assert_refused("/no/such/fish.xml", "model_path:=/no/such/fish.xml")

    def test_servo_zero_offsets_of_three_servos(self):
        self.assert_refused("servo_zero_offsets has 3 values", "servo_zero_offsets:=0.05 0 0")

    def test_servo_zero_offset_beyond_the_joint_limit(self):
        self.assert_refused("servo_zero_offsets [1] (joint2) = 2 rad", "servo_zero_offsets:=0 2 0 0")

    def test_servo_zero_offsets_not_numbers(self):
        self.assert_refused("servo_zero_offsets = '0 x 0 0'", "servo_zero_offsets:=0 x 0 0")

    def test_tank_not_a_rectangle(self):
        self.assert_refused("tank = '1 0 0 1'", "tank:=1 0 0 1")

    def test_wrong_type(self):
        self.assert_refused("real_time_factor", "real_time_factor:=fast")


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "sim_bad_params", SimBadParams)
