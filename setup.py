from glob import glob

from setuptools import find_packages, setup

package_name = "dual_learner"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["data/*.yaml"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        # the presets, and the PlotJuggler and Foxglove layouts
        ("share/" + package_name + "/config", glob("config/*.yaml") + glob("config/*.xml") + glob("config/*.json")),
        ("share/" + package_name + "/config/examples", glob("config/examples/*.yaml")),
        ("share/" + package_name + "/launch", glob("launch/*.launch.py")),
    ],
    python_requires=">=3.10",
    install_requires=["numpy", "numba", "pyyaml", "matplotlib", "pymunk", "setuptools"],
    extras_require={
        # ROS 2 from PyPI wheels; a machine with a ROS installation skips this extra.
        "ros": ["ros-rclpy", "ros-std-msgs", "ros-sensor-msgs", "ros-geometry-msgs", "ros-nav-msgs",
                "ros-rosgraph-msgs", "ros-std-srvs", "ros-rmw-fastrtps-cpp", "ros-ament-index-python",
                "rosbags"],
        "test": ["pytest", "scipy", "colcon-common-extensions", "ruff", "pyarrow", "dask[distributed]", "dask-jobqueue",
                 "gymnasium[mujoco]", "sympy"],
        # dual_learner.gym: the paper's plants as Gymnasium environments; the gym task: any
        # Gymnasium environment as the plant (MuJoCo's InvertedPendulum-v5 and
        # InvertedDoublePendulum-v5 in its presets).
        "gym": ["gymnasium[mujoco]"],
        # dual-learner sweep writes its table as Parquet; docs/SWEEPS.md opens it with pandas.
        "sweep": ["pyarrow", "pandas"],
        # --dask: sweeps on a LocalCluster or a running scheduler.
        "dask": ["dask[distributed]", "dask-jobqueue"],
        # make bench compares the engine with Gymnasium's CartPole-v1 env.step; make profile-graph
        # samples the graph's nodes with py-spy.
        "bench": ["gymnasium", "py-spy"],
        # dual-learner compare (make compare, in a venv of its own): PPO and SAC from sbx, the JAX
        # port of Stable-Baselines3 (about twice SB3's SAC steps/s here); it imports
        # Stable-Baselines3 and so torch, pinned to the release whose CPU build pip finds on this
        # project's machines.
        "compare": ["sbx-rl==0.28.0", "torch==2.13.0", "gymnasium[mujoco]"],
    },
    zip_safe=True,
    maintainer="dual_learner maintainers",
    maintainer_email="maintainers@dual-learner.invalid",
    description="Combinatorial ICO + actor-critic learning (Manoonpong et al. 2013) for ROS 2",
    license="Apache-2.0",
    # The nodes' executables are small scripts, not console_scripts: a console_scripts wrapper
    # spends its first ~0.15 s in importlib.metadata, where a Ctrl-C is a KeyboardInterrupt
    # traceback; these import the package's signal handlers first (bin/*).
    scripts=sorted(glob("bin/*")),
    entry_points={
        "console_scripts": [
            "dual-learner = dual_learner.cli:main",
            "dual-learner-graph-demo = dual_learner.tools.graph_demo:main",
        ],
    },
)
