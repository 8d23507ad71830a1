<?xml version="1.0"?>
<package format="3">
  <name>mpar</name>
  <version>0.1.0</version>
  <description>Mobile projective augmented reality for construction co-robots: a camera-projector rig keeps BIM information projected at its as-planned place while the robot moves.</description>
  <maintainer email="dev@mpar.local">MPAR developers</maintainer>
  <license>Apache-2.0</license>

  <!-- Every package .ci/install-deps installs, by its rosdep key (ros/rosdistro rosdep/base.yaml;
       fastrtps, fastcdr, cyclonedds and apriltag are ROS distribution packages of the same
       libraries, which rosdep resolves when ROS_DISTRO is set). install-deps also installs, with
       no rosdep key: fastddsgen and fastdds-tools (Debian only; build), openbox (window sink
       test), cyclonedds-tools (idlc; the cyclonedds key brings it), build-essential and the
       colcon plugins (the build tool itself). libopencv-contrib-dev, libgmock-dev and
       libbenchmark-dev are installed but no target uses them, so they are not declared. -->
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>pkg-config</buildtool_depend>
  <buildtool_depend>git</buildtool_depend>

  <!-- Header-only or build-time only. -->
  <build_depend>eigen</build_depend>
  <build_depend>nanoflann</build_depend>
  <build_export_depend>eigen</build_export_depend>

  <!-- Linked by the libraries and needed at run time (headers of fastrtps, fastcdr, yaml-cpp and
       OpenCV appear in installed headers, so depend covers build, export and exec). -->
  <depend>fastrtps</depend>
  <depend>fastcdr</depend>
  <depend>yaml-cpp</depend>
  <depend>libopencv-dev</depend>
  <depend>apriltag</depend>
  <depend>libosmesa6-dev</depend>
  <depend>assimp-dev</depend>
  <depend>libzstd-dev</depend>
  <depend>liblz4-dev</depend>
  <depend>libpcl-all-dev</depend>

  <test_depend>gtest</test_depend>
  <test_depend>cyclonedds</test_depend>
  <test_depend>libx11-dev</test_depend>
  <test_depend>xvfb</test_depend>
  <test_depend>iproute2</test_depend>
  <test_depend>clang-format</test_depend>
  <test_depend>nodejs</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
