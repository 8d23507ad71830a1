<?xml version="1.0"?>
<package format="3">
  <name>mpar</name>
  <version>0.1.0</version>
  <description>Mobile projective augmented reality for construction co-robots: a camera-projector rig keeps BIM information projected at its as-planned place while the robot moves.</description>
  <maintainer email="dev@mpar.local">MPAR developers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>fastddsgen</build_depend>
  <depend>libfastrtps-dev</depend>
  <depend>libyaml-cpp-dev</depend>
  <test_depend>libgtest-dev</test_depend>
  <test_depend>cyclonedds-dev</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
