"""Recording and reading run data: the telemetry stream (`telemetry`), ROS bags, CARMEN logs."""
