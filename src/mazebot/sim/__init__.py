"""The TurtleBot 2 simulator: kinematics, contacts and bumpers, Kinect laser, odometry."""

from mazebot.sim.simulator import SimStep, Simulator, bumper_for_angle

__all__ = ["SimStep", "Simulator", "bumper_for_angle"]
