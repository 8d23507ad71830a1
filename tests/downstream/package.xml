<?xml version="1.0"?>
<package format="3">
  <name>mpar_downstream_check</name>
  <version>0.1.0</version>
  <description>A package outside MPAR that uses the installed MPAR: find_package(mpar), mpar::runtime, the messages and mpar::conversions. Built and run by MPAR's downstream_package test.</description>
  <maintainer email="dev@mpar.local">MPAR developers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>cmake</buildtool_depend>
  <depend>mpar</depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
