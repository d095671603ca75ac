"""Tools around the node graph: the test harness (a graph without `ros2 launch`), the graph demo,
and the bare rclpy chain the graph benchmark compares with."""
