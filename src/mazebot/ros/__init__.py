"""ROS 1 adapters: the explorer as a rospy node on the TurtleBot 2 topics, and the simulator as a
stand-in robot. Thin: message conversion and timers only; the brain is the same core as in
simulation. rospy is imported lazily (`mazebot.ros.env.import_ros`), so nothing else in mazebot
needs ROS installed.
"""
