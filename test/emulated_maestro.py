#!/usr/bin/python3
"""An emulated Pololu Maestro on a pseudo-terminal, for testing servo_driver without hardware.

It speaks the compact protocol (Set Target 0x84, Set Speed 0x87, Set Acceleration 0x89,
Get Position 0x90, Get Moving State 0x93, Get Errors 0xA1, Go Home 0xA2), keeps the targets, answers
position queries with the current target (servos arrive instantly), and keeps an error register
(protocol errors, and the serial timeout when --serial-timeout is given).

The slave end of the pty is linked at --link, so the driver's `port` can point at it. While the
--control file exists (or after SIGUSR1, until the next SIGUSR1) the port is dropped: the pty is
closed and the link removed, as when a USB cable is pulled. Removing the file restores it on a new
pty behind the same link. Every complete command is appended to --log as hex bytes, one per line.

With --publish TOPIC the board is the rehearsal tank's servos (launch/tank.launch): after every
read that set a target of the calibrated channels, the four servos' angles (radians, from the
targets through --calibration, servo_driver's own parameter file) are published on that ROS topic
as asc_fish/JointCommand, stamped with the ROS time (sim time when /use_sim_time), for the tank's
simulator to swim. A channel not driven yet (target 0) holds angle 0.

Arguments of the form a:=b (added by roslaunch) are ignored.
"""
import argparse
import os
import select
import signal
import sys
import time
import tty

SET_TARGET, SET_SPEED, SET_ACCEL = 0x84, 0x87, 0x89
GET_POSITION, GET_MOVING, GET_ERRORS, GO_HOME = 0x90, 0x93, 0xA1, 0xA2
DATA_BYTES = {SET_TARGET: 3, SET_SPEED: 3, SET_ACCEL: 3, GET_POSITION: 1, GET_MOVING: 0,
              GET_ERRORS: 0, GO_HOME: 0}
ERR_PROTOCOL = 1 << 4
ERR_TIMEOUT = 1 << 5


class Maestro:
    def __init__(self, channels):
        self.channels = channels
        self.targets = [0] * channels
        self.errors = 0
        self.pending = []  # command byte + data bytes so far

    def feed(self, byte):
        """Takes one received byte; returns (complete command bytes or None, reply bytes)."""
        if byte & 0x80:
            if self.pending:
                self.errors |= ERR_PROTOCOL  # a command interrupted by the next one
            if byte not in DATA_BYTES:
                self.errors |= ERR_PROTOCOL
                self.pending = []
                return None, b""
            self.pending = [byte]
        elif not self.pending:
            self.errors |= ERR_PROTOCOL  # a data byte with no command
            return None, b""
        else:
            self.pending.append(byte)
        if len(self.pending) < 1 + DATA_BYTES[self.pending[0]]:
            return None, b""
        cmd, self.pending = self.pending, []
        return cmd, self.execute(cmd)

    def execute(self, cmd):
        op = cmd[0]
        if op in (SET_TARGET, SET_SPEED, SET_ACCEL, GET_POSITION) and cmd[1] >= self.channels:
            self.errors |= ERR_PROTOCOL
            return b""
        if op == SET_TARGET:
            self.targets[cmd[1]] = cmd[2] | (cmd[3] << 7)
        elif op == GET_POSITION:
            v = self.targets[cmd[1]]
            return bytes([v & 0xFF, v >> 8])
        elif op == GET_MOVING:
            return b"\x00"
        elif op == GET_ERRORS:
            e, self.errors = self.errors, 0
            return bytes([e & 0xFF, e >> 8])
        elif op == GO_HOME:
            self.targets = [0] * self.channels
        return b""


class Port:
    """A pty whose slave is linked at `link`; both ends stay open here so the master never sees EIO
    while the driver is between connections."""

    def __init__(self, link):
        self.link = link
        self.master = self.slave = None

    def up(self):
        self.master, self.slave = os.openpty()
        tty.setraw(self.slave)
        tmp = self.link + ".tmp"
        if os.path.lexists(tmp):
            os.unlink(tmp)
        os.symlink(os.ttyname(self.slave), tmp)
        os.replace(tmp, self.link)  # atomic: the driver never sees a half-made link

    def down(self):
        if os.path.lexists(self.link):
            os.unlink(self.link)
        for fd in (self.master, self.slave):
            if fd is not None:
                os.close(fd)
        self.master = self.slave = None


class TargetPublisher:
    """The targets of the four calibrated channels as joint angles on a ROS topic (--publish)."""

    def __init__(self, topic, calibration_path):
        import rospy
        import yaml
        from asc_fish.msg import JointCommand
        with open(calibration_path) as f:
            cal = yaml.safe_load(f)
        self.channels = cal.get("channels", [0, 1, 2, 3])
        self.centre = cal.get("centre_us", [1500.0] * 4)
        self.per_rad = cal.get("us_per_rad", [636.62] * 4)
        self.direction = cal.get("direction", [1] * 4)
        for key, v in (("channels", self.channels), ("centre_us", self.centre), ("us_per_rad", self.per_rad),
                       ("direction", self.direction)):
            if len(v) != 4:
                raise SystemExit("emulated_maestro: %s in %s has %d values, not 4" % (key, calibration_path, len(v)))
        self.rospy = rospy
        self.msg = JointCommand
        rospy.init_node("emulated_maestro", anonymous=True, disable_signals=True)
        self.pub = rospy.Publisher(topic, JointCommand, queue_size=10, tcp_nodelay=True)

    def angles(self, targets):
        out = []
        for j, ch in enumerate(self.channels):
            t = targets[ch]
            out.append(0.0 if t == 0 else (t / 4.0 - self.centre[j]) / (self.direction[j] * self.per_rad[j]))
        return out

    def publish(self, targets):
        m = self.msg()
        m.header.stamp = self.rospy.Time.now()
        m.name = ["joint1", "joint2", "joint3", "joint4"]
        m.position = self.angles(targets)
        self.pub.publish(m)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--link", required=True, help="path of the symlink to the pty slave")
    parser.add_argument("--log", help="append each received command here (hex)")
    parser.add_argument("--control", help="while this file exists the port is dropped")
    parser.add_argument("--log-times", action="store_true",
                        help="start each logged command with its arrival time (s, monotonic clock)")
    parser.add_argument("--channels", type=int, default=24)
    parser.add_argument("--serial-timeout", type=float, default=0.0,
                        help="s without a byte after the first one sets the serial timeout error")
    parser.add_argument("--publish", metavar="TOPIC",
                        help="publish the servos' angles (asc_fish/JointCommand) on this ROS topic")
    parser.add_argument("--calibration", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..",
                                                              "config", "maestro.yaml"),
                        help="--publish: servo_driver's parameter file (channels, centre_us, us_per_rad, direction)")
    args = parser.parse_args([a for a in sys.argv[1:] if ":=" not in a])

    os.makedirs(os.path.dirname(os.path.abspath(args.link)), exist_ok=True)
    maestro = Maestro(args.channels)
    port = Port(args.link)
    log = open(args.log, "a", buffering=1) if args.log else None
    state = {"toggled_down": False, "stop": False}
    signal.signal(signal.SIGUSR1, lambda *_: state.update(toggled_down=not state["toggled_down"]))
    signal.signal(signal.SIGTERM, lambda *_: state.update(stop=True))
    signal.signal(signal.SIGINT, lambda *_: state.update(stop=True))

    publisher = TargetPublisher(args.publish, args.calibration) if args.publish else None
    port.up()
    last_byte = None
    while not state["stop"]:
        want_down = state["toggled_down"] or bool(args.control and os.path.exists(args.control))
        if want_down and port.master is not None:
            port.down()
            maestro.pending = []
            if log:
                log.write("# dropped\n")
        elif not want_down and port.master is None:
            port.up()
            if log:
                log.write("# restored\n")
        if port.master is None:
            time.sleep(0.02)
            continue
        try:
            ready, _, _ = select.select([port.master], [], [], 0.02)
        except InterruptedError:
            continue
        if args.serial_timeout > 0 and last_byte is not None and \
                time.monotonic() - last_byte > args.serial_timeout:
            maestro.errors |= ERR_TIMEOUT
            last_byte = None
        if not ready:
            continue
        try:
            data = os.read(port.master, 4096)
        except OSError:
            continue
        last_byte = time.monotonic()
        reply = b""
        targets_set = False
        for b in data:
            cmd, out = maestro.feed(b)
            targets_set = targets_set or (cmd is not None and cmd[0] in (SET_TARGET, GO_HOME))
            if cmd is not None and log:
                stamp = "%.6f " % time.monotonic() if args.log_times else ""
                log.write(stamp + " ".join("%02x" % x for x in cmd) + "\n")
            reply += out
        if reply:
            os.write(port.master, reply)
        if publisher and targets_set:
            publisher.publish(maestro.targets)
    port.down()


if __name__ == "__main__":
    main()
